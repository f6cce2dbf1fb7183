"""Every file and every doc section that a comment or a doc names exists. Comments and docs
point at each other ("asserted in Source/VisCache/VisCacheShared.h", docs/DESIGN.md, "What the
cache costs"); a renamed file, a moved heading or a note that never was part of the repository
leaves a pointer that leads nowhere, and nothing else notices. Scanned: the tracked text files
of Source/, Shaders/, Tests/ (but Tests/Data/), scripts/, docs/, .ci/, README.md and
CMakeLists.txt: the whole of a Markdown file, the comments and docstrings of code (its string
literals only for the docs and sections they cite) and its `#include "..."` lines.

- A file name or path (a token ending in one of EXTENSIONS) must be a tracked file: as a path
  from the repository root, from the citing file's folder or from an include root (Shaders/,
  Source/, Tests/: the roots the CMake files give the compilers); a bare name without a slash
  may be any tracked file's name. Not references, so not checked: URLs, absolute paths
  (/usr/...), paths under the output folders .gitignore keeps out (build/, out/, results/),
  names with placeholders or globs (<name>, {x}, *, $VAR, %s), a kind of file (.gltf),
  `#include <...>` and the headers so included (system and third-party), Python imports, a
  name that the repository's code spells as a string literal of its own (a file it writes, or
  reads from outside the repository: run.json, a temporary test scene, a model of Debian's
  assimp-testmodels package), and ALLOWED, each entry with its reason.
- A cited section must be a Markdown heading of the doc named: docs/DESIGN.md, "Measuring";
  docs/USAGE.md "RTXDIPass"; docs/DESIGN.md ("Scale-free numerics"); the section "Unbiasedness
  at full power" of docs/RESULTS-ARCHIVE.md; with no doc named, the section "Unbiasedness at full
  power" is a heading of docs/ or README.md. It matches ignoring case, formatting and
  surrounding punctuation, or as the heading's beginning up to a word boundary ("What the cache
  costs" cites "What the cache costs: tracing suite"). A paragraph's bold lead is no heading:
  cite the heading above it ("What the cache costs": Knowing when not to cache).

The failure lists every dangling reference as file:line: 'reference', so they can be fixed at
once."""
import bisect
import io
import os
import posixpath
import re
import subprocess
import tokenize
import unittest

SOURCE_DIR = (os.environ.get("VISCACHE_SOURCE_DIR")
              or os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")))

SELF = "Tests/Python/" + os.path.basename(__file__)  # its literals (ALLOWED) name no file it writes
SCANNED_FOLDERS = ("Source/", "Shaders/", "Tests/", "scripts/", "docs/", ".ci/")
SCANNED_FILES = ("README.md", "CMakeLists.txt")
SKIPPED_FOLDERS = ("ThirdParty/", "Tests/Data/")
MAX_BYTES = 1 << 20
INCLUDE_ROOTS = ("Shaders", "Source", "Tests")
OUTPUT_FOLDERS = ("build/", "out/", "results/")
# What a file name ends in: the kinds of file the repository has, and the ones it writes.
EXTENSIONS = ("md", "h", "hpp", "c", "cpp", "glsl", "comp", "py", "sh", "cmake", "txt", "json", "csv",
              "gltf", "glb", "bin", "png", "jpg", "exr", "args", "dict", "supp", "js")

# Names that look like files but are not files of the repository, each with why: only those
# that no rule above covers (test_every_allowed_name_is_still_needed says which are left). A
# token is allowed when it is an entry or ends in "/" + an entry.
ALLOWED = {
    # Products named like files.
    "Node.js": "the JavaScript runtime (the glTF validator of the scene tests runs on it)",
    "three.js": "a JavaScript 3D library, cited for how glTF viewers loop animations",
    # Files of other projects, cited as theirs.
    "scripts/RTXDI.py": "Falcor's Mogwai script of that path (our copy of it is "
                        "Tests/Python/scripts/RTXDI.py)",
    "BoxTextured0.bin": "the buffer that assimp-testmodels' MissingBin/BoxTextured.gltf names and "
                        "lacks, in the message docs/ROBUSTNESS.md quotes",
    # A placeholder of a usage line (its other arguments, a.exr b.exr, are names the tests use).
    "heatmap.exr": "the -e argument of imagecompare's usage line",
    # Files the tests write or miss on purpose, in the messages docs/ROBUSTNESS.md quotes.
    "huge.gltf": "the scene SceneImporter.HostileImagesAreRefusedNamingTheImage writes into its "
                 "test folder (the name is made from its case name)",
    "Tests/Data/gltf/hostile/does_not_exist.bin": "the buffer missing_buffer_file.gltf names and "
                                                  "must not find",
    # An include named by a define: the shader compiler opens the file the define's value names.
    "RESTIRDI_VISIBILITY_RULE_FILE": "the define ReSTIRDI sets to its visibility rule's shader, "
                                     "which Visibility/FinalVisibility.glsl includes",
}
# The benchmark's result files, written into --output-dir (under results/, not committed) and
# named by the docs that describe them; the table names are not literals of the scripts.
for _name in ("frames.csv", "images.csv", "tiles.csv", "grid.csv", "scaling.csv"):
    ALLOWED[_name] = "a table scripts/bench/run.py writes into its --output-dir"

C_LIKE = (".h", ".hpp", ".c", ".cpp", ".glsl", ".comp", ".js")
HASH_COMMENTED = (".sh", ".cmake", ".dict", ".supp")

_EXT = "|".join(EXTENSIONS)
TOKEN = re.compile(r"[\w./~$%*{}<>+@-]+")
FILE_NAME = re.compile(r"\.(?:%s)$" % _EXT)
PLACEHOLDER = re.compile(r"[*{}<>$%~@]")
URL = re.compile(r"\b[a-zA-Z][a-zA-Z0-9+.-]*://\S+")
LITERAL_FILE_NAME = re.compile(r"^(?:[\w.+-]+/)*[\w+-][\w.+-]*\.(?:%s)$" % _EXT)
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SYSTEM_INCLUDE = re.compile(r"^\s*#\s*include\s*<([^>]+)>", re.M)
# The doc a section citation names, then how the section follows it, then the quoted names.
_DOC = r"(?P<doc>[\w./-]*[\w-]\.md)`?(?:'s)?"
_QUOTED = r'\\?"(?P<name>[^"\\]+)\\?"'
_MORE = r'(?P<more>(?:\s*(?:,|,?\s*and|,?\s*or)\s*\\?"[^"\\]+\\?")*)'
DOC_THEN_SECTION = re.compile(_DOC + r"(?:\s*,\s*|\s+|\s*\(\s*|\s*,?\s*(?:the\s+)?sections?\s+)" + _QUOTED + _MORE)
SECTION_THEN_NAME = re.compile(r"\bsections?\s+" + _QUOTED + _MORE +
                               r"(?:\s+(?:of|in)\s+`?(?P<doc>[\w./-]*[\w-]\.md)\b)?", re.I)
NAME_THEN_SECTION = re.compile(_QUOTED + _MORE + r"\s+sections?\b(?:\s+(?:of|in)\s+`?(?P<doc>[\w./-]*[\w-]\.md)\b)?")
MORE_NAMES = re.compile(r'\\?"([^"\\]+)\\?"')
HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^ {0,3}(```|~~~)")


def tracked_files():
    """The repository's files, relative and with '/': git's list, or a walk without git."""
    try:
        out = subprocess.run(["git", "-C", SOURCE_DIR, "ls-files", "-z"], capture_output=True, check=True,
                             timeout=60).stdout.decode("utf-8", "replace")
        files = [f for f in out.split("\0") if f and os.path.isfile(os.path.join(SOURCE_DIR, f))]
        if files:
            return files
    except (OSError, subprocess.SubprocessError):
        pass
    files = []
    for folder, dirs, names in os.walk(SOURCE_DIR):
        dirs[:] = [d for d in dirs if d not in (".git", "build", "out", "results", "__pycache__")]
        for name in names:
            files.append(os.path.relpath(os.path.join(folder, name), SOURCE_DIR).replace(os.sep, "/"))
    return files


def read_text(path):
    """The file's text, or None for a binary or oversized file."""
    full = os.path.join(SOURCE_DIR, path)
    if os.path.getsize(full) > MAX_BYTES:
        return None
    with open(full, "rb") as f:
        data = f.read()
    if b"\0" in data[:8192]:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def c_segments(text):
    """(line, text, kind) of a C, C++, GLSL or JavaScript file: 'prose' per comment line,
    'literal' per string literal."""
    out = []
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif text.startswith("//", i):
            end = text.find("\n", i)
            end = n if end < 0 else end
            out.append((line, re.sub(r"^/+[!<]?", "", text[i:end]), "prose"))
            i = end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end
            for k, part in enumerate(text[i + 2:end].split("\n")):
                out.append((line + k, re.sub(r"^\s*\*+(?!/)", "", part), "prose"))
            line += text.count("\n", i, end)
            i = end + 2
        elif c == "R" and text.startswith('R"', i) and (i == 0 or not re.match(r"[A-Za-z0-9_]", text[i - 1])
                                                         or text[i - 1] in "8uUL"):
            m = re.compile(r'R"([^(\s]{0,16})\(').match(text, i)
            if not m:
                i += 1
                continue
            close = ")" + m.group(1) + '"'
            end = text.find(close, m.end())
            end = n if end < 0 else end
            for k, part in enumerate(text[m.end():end].split("\n")):
                out.append((line + k, part, "literal"))
            line += text.count("\n", i, end)
            i = end + len(close)
        elif c == '"' or (c == "'" and not (i > 0 and text[i - 1].isalnum())):
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            if c == '"':
                out.append((line, text[i + 1:j], "literal"))
            i = j + 1
        else:
            i += 1
    return out


def python_segments(text):
    """(line, text, kind) of a Python file: comments and triple-quoted strings (docstrings) are
    'prose', other strings 'literal'; import lines give nothing."""
    out = []
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError, IndentationError):
        return [(k + 1, line.partition("#")[2], "prose") for k, line in enumerate(text.split("\n")) if "#" in line]
    for token in tokens:
        if token.type == tokenize.COMMENT:
            out.append((token.start[0], token.string.lstrip("#"), "prose"))
        elif token.type == tokenize.STRING:
            m = re.match(r'(?is)^[rbuf]*("""|\'\'\'|"|\')(.*)\1$', token.string)
            if not m:
                continue
            kind = "prose" if len(m.group(1)) == 3 else "literal"
            for k, part in enumerate(m.group(2).split("\n")):
                out.append((token.start[0] + k, part, kind))
    return out


def hash_segments(text):
    """(line, text, 'prose') of the # comments of a shell, CMake or libFuzzer file."""
    out = []
    for k, line in enumerate(text.split("\n")):
        m = re.search(r"(?:^|\s)#(.*)$", line)
        if m and line[:m.start()].count('"') % 2 == 0 and line[:m.start()].count("'") % 2 == 0:
            out.append((k + 1, m.group(1), "prose"))
    return out


def segments(path, text):
    """(line, text, kind) of what a file says: 'prose' (checked), 'literal' (a string of code:
    only its docs are checked) and 'include' (the file name of an #include "...")."""
    name = posixpath.basename(path)
    if path.endswith(".md"):
        return [(k + 1, line, "prose") for k, line in enumerate(text.split("\n"))]
    if path.endswith(C_LIKE):
        found = c_segments(text)
        for k, line in enumerate(text.split("\n")):
            m = INCLUDE.match(line)
            if m:
                found = [s for s in found if not (s[0] == k + 1 and s[2] == "literal")]
                found.append((k + 1, m.group(1), "include"))
        return found
    if path.endswith(".py"):
        return python_segments(text)
    if path.endswith(HASH_COMMENTED) or name == "CMakeLists.txt" or text.startswith("#!/"):
        return hash_segments(text)
    return []


def normalize_heading(text):
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # [text](link) -> text
    text = re.sub(r"\{#[^}]*\}", "", text)
    text = re.sub(r"[`*]", "", text)
    text = re.sub(r"\s+", " ", text).strip().lower()
    return text.strip(" .,:;!?()'\"#")


def headings_of(text):
    found, fenced = [], False
    for line in text.split("\n"):
        if FENCE.match(line):
            fenced = not fenced
        elif not fenced:
            m = HEADING.match(line)
            if m:
                found.append(normalize_heading(m.group(2)))
    return found


def cites_heading(name, headings):
    wanted = normalize_heading(re.sub(r"^#+\s*", "", name))
    for heading in headings:
        if heading == wanted or (heading.startswith(wanted) and not heading[len(wanted)].isalnum()):
            return True
    return False


class Repository:
    """The tracked files, their headings, and every reference found, dangling or not."""

    def __init__(self):
        self.files = tracked_files()
        self.tracked = set(self.files)
        self.by_name = {}
        for f in self.files:
            self.by_name.setdefault(posixpath.basename(f), []).append(f)
        self.headings = {}
        self.texts = {}
        for f in self.files:
            if f.startswith(SKIPPED_FOLDERS) or not (f.startswith(SCANNED_FOLDERS) or f in SCANNED_FILES
                                                      or f.endswith(".md")):
                continue
            text = read_text(f)
            if text is None:
                continue
            if f.endswith(".md"):
                self.headings[f] = headings_of(text)
            if f.startswith(SCANNED_FOLDERS) or f in SCANNED_FILES:
                self.texts[f] = text
        self.segments = {f: segments(f, text) for f, text in self.texts.items()}
        # The names the code itself spells as string literals: files it writes or reads from
        # outside the repository.
        self.allowed_used = set()
        self.code_names, self.system_headers = set(), set()
        for f, found in self.segments.items():
            for _, text, kind in found:
                if f != SELF and kind == "literal" and LITERAL_FILE_NAME.match(text.strip()):
                    self.code_names.add(re.sub(r"^(\./|\.\./)+", "", text.strip()))
            if f.endswith(C_LIKE):
                for header in SYSTEM_INCLUDE.findall(self.texts[f]):
                    self.system_headers.update((header, posixpath.basename(header)))
        self.code_name_tails = {posixpath.basename(name) for name in self.code_names}

    def resolve(self, token, citing):
        """The tracked files `token` names from file `citing` (empty: none)."""
        folder = posixpath.dirname(citing)
        for base in ("", folder) + INCLUDE_ROOTS:
            candidate = posixpath.normpath(posixpath.join(base, token))
            if candidate in self.tracked:
                return [candidate]
        if "/" not in token:
            return self.by_name.get(token, [])
        return []

    def is_allowed(self, token):
        """Whether `token` is a name that is no file of ours: ALLOWED, a header the code
        includes with <...>, or a name the code spells as a string literal."""
        token = re.sub(r"^(\./|\.\./)+", "", token)
        if token in self.system_headers or token in self.code_names:
            return True
        if "/" not in token and token in self.code_name_tails:  # Cube.gltf of IncorrectVertexArrays/Cube.gltf
            return True
        entries = [entry for entry in ALLOWED if token == entry or token.endswith("/" + entry)]
        self.allowed_used.update(entries)
        return bool(entries)

    def file_tokens(self, text, only_docs):
        text = URL.sub(" ", text)
        for m in TOKEN.finditer(text):
            token = m.group(0).rstrip(".-").lstrip("-")
            if not FILE_NAME.search(token) or (only_docs and not token.endswith(".md")):
                continue
            stem = posixpath.basename(token)
            if not re.match(r"[\w+-]", stem) or (token.startswith(".") and not token.startswith(("./", "../"))):
                continue  # ".gltf", ".gltf/.glb": a kind of file, not a file
            if PLACEHOLDER.search(token) or token.startswith("/") or token.startswith(OUTPUT_FOLDERS):
                continue
            yield token

    def dangling_files(self):
        dangling = []
        for f, found in self.segments.items():
            for line, text, kind in found:
                tokens = [text.strip()] if kind == "include" else self.file_tokens(text, kind == "literal")
                for token in tokens:
                    if not self.resolve(token, f) and not self.is_allowed(token):
                        dangling.append(f"{f}:{line}: {token!r}")
        return dangling

    def flattened(self, f, kind):
        """The file's segments of `kind` joined by spaces (citations wrap lines), with a function
        from an offset to its line."""
        starts, lines, parts, offset = [], [], [], 0
        for line, text, k in self.segments[f]:
            if k != kind:
                continue
            starts.append(offset)
            lines.append(line)
            parts.append(text.strip())
            offset += len(parts[-1]) + 1
        return " ".join(parts), lambda at: lines[bisect.bisect_right(starts, at) - 1]

    def section_docs(self, doc, citing):
        if doc is None:
            return [d for d in self.headings if d.startswith("docs/") or d == "README.md"]
        return [d for d in self.resolve(doc, citing) if d in self.headings]

    def dangling_sections(self):
        dangling = []
        for f in self.segments:
            for kind in ("prose", "literal"):
                text, line_of = self.flattened(f, kind)
                text = URL.sub(lambda m: " " * len(m.group(0)), text)
                seen = set()
                for pattern in (DOC_THEN_SECTION, SECTION_THEN_NAME, NAME_THEN_SECTION):
                    for m in pattern.finditer(text):
                        if m.start("name") in seen:
                            continue
                        seen.add(m.start("name"))
                        docs = self.section_docs(m.group("doc"), f)
                        if m.group("doc") and not docs:
                            continue  # a doc that is not there: dangling_files reports it
                        names = [m.group("name")] + MORE_NAMES.findall(m.group("more") or "")
                        for name in names:
                            if re.search(r"[{}<>]", name):
                                continue  # a template, "{name}", not a name
                            if not any(cites_heading(name, self.headings[d]) for d in docs):
                                where = (m.group("doc") + ", " if m.group("doc") else "section ") + f'"{name}"'
                                dangling.append(f"{f}:{line_of(m.start('name'))}: {where!r}")
        return dangling


class References(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.repository = Repository()
        cls.dangling_files = cls.repository.dangling_files()
        cls.dangling_sections = cls.repository.dangling_sections()

    def test_the_scan_sees_the_repository(self):
        # A scan that reads nothing passes everything: it must see the docs and their headings.
        self.assertIn("docs/DESIGN.md", self.repository.texts)
        self.assertIn("what the cache costs", self.repository.headings["docs/DESIGN.md"])
        self.assertTrue(cites_heading("What the cache costs", self.repository.headings["docs/RESULTS-ARCHIVE.md"]))
        self.assertGreater(len(self.repository.segments), 200)

    def test_every_named_file_exists(self):
        if self.dangling_files:
            self.fail(f"{len(self.dangling_files)} names of files the repository does not have (fix the name, "
                      "or add it to ALLOWED saying why it is no file of ours):\n" + "\n".join(self.dangling_files))

    def test_every_cited_section_exists(self):
        if self.dangling_sections:
            self.fail(f"{len(self.dangling_sections)} sections the cited doc does not have (no heading starts "
                      "so):\n" + "\n".join(self.dangling_sections))

    def test_every_allowed_name_is_still_needed(self):
        # An entry that nothing names any more, or that another rule covers, only hides the next
        # dangling reference of that name.
        unused = sorted(set(ALLOWED) - self.repository.allowed_used)
        self.assertEqual(unused, [], "ALLOWED entries no dangling name needs: remove them")


if __name__ == "__main__":
    unittest.main()
