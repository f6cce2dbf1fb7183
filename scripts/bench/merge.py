#!/usr/bin/python3
"""Joins the output folders of the shards of one scripts/bench/run.py run (`--shard i/n`, every
i of n, e.g. the jobs of a CI matrix or a Slurm array) into the folder the unsharded run writes:
the same tables with the same rows in the same order, and the same run.json.

    /usr/bin/python3 scripts/bench/merge.py --output-dir results/bench-hard shard-1 shard-2 ...

Rows keep their shard's values; what only a whole run has is combined: `seconds` and
`phaseSeconds` are the sums over the shards (the machine time the run took), `started` the
earliest start, `machine` the first shard's (with `machines` listing every shard's when they
differ), the captures are copied and their paths rewritten. Shards of different commits, trees
or settings are refused: their rows do not measure one thing.
"""
import argparse
import copy
import json
import os
import re
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run  # noqa: E402

# Row fields that name a file under the shard's output folder.
PATH_FIELDS = ("exr", "image", "reference")


def load_shards(folders):
    shards = []
    for folder in folders:
        path = os.path.join(folder, "run.json")
        with open(path) as f:
            data = json.load(f)
        if "shard" not in data:
            raise ValueError(f"{path}: not a shard (run.py --shard i/n writes one)")
        shards.append((os.path.abspath(folder), data))
    return sorted(shards, key=lambda s: s[1]["shard"]["index"])


def comparable_settings(data):
    """The settings every shard must share: all but the properties a shard's runners reported
    (a shard that rendered no repeat reported none)."""
    settings = copy.deepcopy(data["settings"])
    for config in settings["configs"]:
        config.pop("effectiveProperties", None)
    return settings


def check_complete(shards):
    """Every shard i of n exactly once, all of one commit, tree and settings."""
    count = shards[0][1]["shard"]["count"]
    indices = [data["shard"]["index"] for _, data in shards]
    if indices != list(range(1, count + 1)) or any(data["shard"]["count"] != count for _, data in shards):
        raise ValueError(f"expected shards 1..{count} of {count} once each, got {indices}")
    first = shards[0][1]
    for folder, data in shards[1:]:
        for key, what in (("commit", "commit"), ("trees", "tree hashes")):
            if data["git"].get(key) != first["git"].get(key):
                raise ValueError(f"{folder}: {what} {data['git'].get(key)} differ from shard 1's {first['git'].get(key)}")
        if comparable_settings(data) != comparable_settings(first):
            raise ValueError(f"{folder}: settings differ from shard 1's")


def job_order(settings):
    """Sort keys that put merged rows in the order an unsharded run appends them: a repeat's
    rows by the repeat's place in run.job_list, the grid by scene, the scaling study alone."""
    args = argparse.Namespace(scenes=settings["scenes"], modes=settings["modes"], seeds=settings["seeds"],
                              first_seed=settings.get("firstSeed", 0))
    jobs = {job: i for i, job in enumerate(run.job_list(args, None))}
    scenes = settings["scenes"]

    def key(table, row):
        if table == "scaling":
            return 0
        if table == "grid":
            return scenes.index(row["scene"])
        return jobs[(row["scene"], row["mode"], row["seed"])]
    return key


def moved_row(row, old_prefix, new_prefix):
    """The row with its capture paths under the merged folder instead of the shard's."""
    row = dict(row)
    for field in PATH_FIELDS:
        value = row.get(field)
        if isinstance(value, str) and value.startswith(old_prefix + os.sep):
            row[field] = new_prefix + value[len(old_prefix):]
    return row


def merged_properties(shards):
    """Per configuration and mode the properties in effect, from whichever shard rendered it."""
    merged = {}
    for _, data in shards:
        for config in data["settings"]["configs"]:
            for mode, properties in config.get("effectiveProperties", {}).items():
                merged.setdefault(config["name"], {}).setdefault(mode, properties)
    return merged


def merged_references(shards):
    """Every scene's reference; a scene two shards measured must have had the same one."""
    references = {}
    for folder, data in shards:
        for scene, ref in data["references"].items():
            known = references.setdefault(scene, ref)
            if known["relMSEFloor"] != ref["relMSEFloor"] or known["path"] != ref["path"]:
                raise ValueError(f"{folder}: the reference of {scene} differs from another shard's")
    return {scene: references[scene] for scene in shards[0][1]["settings"]["scenes"] if scene in references}


def unsharded_command(command):
    """A shard's command without its --shard: the command whose run the merge rebuilds."""
    return re.sub(r"\s--shard\s+\S+", "", command)


def merge(folders, output_dir):
    shards = load_shards(folders)
    check_complete(shards)
    first = shards[0][1]
    key = job_order(first["settings"])
    new_prefix = os.path.relpath(output_dir, run.ROOT)
    out = {table: [] for table in ("frames", "tiles", "images", "grid", "scaling")}
    for folder, data in shards:
        old_prefix = os.path.relpath(folder, run.ROOT)
        captures = os.path.join(folder, "captures")
        if os.path.isdir(captures):
            shutil.copytree(captures, os.path.join(output_dir, "captures"), dirs_exist_ok=True)
        for table in out:
            out[table] += [moved_row(row, old_prefix, new_prefix) for row in data.get(table, [])]
    for table, rows in out.items():
        rows.sort(key=lambda row: key(table, row))  # stable: a repeat's rows keep their order
    properties = merged_properties(shards)
    settings = copy.deepcopy(first["settings"])
    for config in settings["configs"]:
        config["effectiveProperties"] = properties.get(config["name"], {})
    phases = {}
    for _, data in shards:
        for phase, value in data["phaseSeconds"].items():
            phases[phase] = round(phases.get(phase, 0.0) + value, 1)
    machines = [data["machine"] for _, data in shards]
    meta = {"command": unsharded_command(first["command"]), "started": min(d["started"] for _, d in shards),
            "seconds": round(sum(d["seconds"] for _, d in shards), 1), "phaseSeconds": phases,
            "loadAverage": first["loadAverage"], "machine": machines[0], "git": first["git"], "settings": settings,
            "references": merged_references(shards)}
    if any(m != machines[0] for m in machines):
        meta["machines"] = machines
    meta["shards"] = [{"index": d["shard"]["index"], "command": d["command"], "seconds": d["seconds"],
                       "started": d["started"]} for _, d in shards]
    run.write_run(output_dir, meta, out)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("shards", nargs="+", help="the output folders of run.py --shard 1/N ... N/N")
    parser.add_argument("--output-dir", required=True, help="the merged run's folder")
    args = parser.parse_args(argv)
    try:
        merge(args.shards, os.path.abspath(args.output_dir))
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"error: {e}")


if __name__ == "__main__":
    main(sys.argv[1:])
