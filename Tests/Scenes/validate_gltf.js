#!/usr/bin/env node
// Validates glTF files with the Khronos glTF-Validator and prints one JSON object per file:
//   {"file": ..., "errors": n, "warnings": n, "infos": n, "hints": n, "messages": [...]}
// External buffers (<Scene>.bin) are read relative to the .gltf, so they are validated too.
// The validator package is looked up in GLTF_VALIDATOR_DIR (its node_modules parent), which
// scripts/install-node-tools.sh fills; a missing package is exit code 2 with a message saying
// how to install it, so a test built on this script fails instead of passing vacuously.
'use strict';
const fs = require('fs');
const path = require('path');

function loadValidator() {
    const dir = process.env.GLTF_VALIDATOR_DIR;
    const candidates = dir ? [path.join(dir, 'node_modules', 'gltf-validator')] : [];
    candidates.push(path.resolve(__dirname, '..', '..', 'build', 'node', 'node_modules', 'gltf-validator'));
    for (const candidate of candidates) {
        if (fs.existsSync(path.join(candidate, 'package.json'))) return require(candidate);
    }
    process.stderr.write('validate_gltf: the gltf-validator package is not installed (looked in ' +
                         candidates.join(', ') + '); run scripts/install-node-tools.sh\n');
    process.exit(2);
}

async function validate(validator, file) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {
        uri: path.basename(file),
        maxIssues: 0, // all of them: the counts must be exact
        externalResourceFunction: (uri) => new Promise((resolve, reject) => {
            const resource = path.resolve(path.dirname(file), decodeURIComponent(uri));
            fs.readFile(resource, (error, data) => error ? reject(error.toString()) : resolve(new Uint8Array(data)));
        }),
    });
    const issues = report.issues;
    // Severity codes of the validator: 0 error, 1 warning, 2 info, 3 hint.
    const severityNames = ['error', 'warning', 'info', 'hint'];
    return {
        file,
        errors: issues.numErrors,
        warnings: issues.numWarnings,
        infos: issues.numInfos,
        hints: issues.numHints,
        validatorVersion: report.validatorVersion,
        messages: issues.messages.filter((m) => m.severity <= 1)
            .map((m) => `${severityNames[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`),
    };
}

async function main() {
    const files = process.argv.slice(2);
    if (files.length === 0) {
        process.stderr.write('usage: validate_gltf.js FILE.gltf [FILE.gltf ...]\n');
        process.exit(2);
    }
    const validator = loadValidator();
    for (const file of files) {
        try {
            process.stdout.write(JSON.stringify(await validate(validator, file)) + '\n');
        } catch (error) {
            process.stderr.write(`validate_gltf: ${file}: ${error}\n`);
            process.exit(1);
        }
    }
}

main();
