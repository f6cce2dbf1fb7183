"""The docs stay readable: README.md a two-minute read, docs/DESIGN.md the decisions with the
measurements behind them in docs/DESIGN-NOTES.md, and every in-document link landing on a heading.

How words are counted: the whitespace-separated tokens of the raw Markdown (ASCII whitespace,
as `wc -w` counts them in a UTF-8 locale), everything included: headings, tables, code, link
targets and HTML comments.

- README.md: at most README_WORDS words in all, and no paragraph (a block between blank lines
  that is no table, list or code) over PARAGRAPH_WORDS.
- docs/DESIGN.md: at most DESIGN_WORDS words in all (the decisions, the contents and the links
  to the notes included), and no section over SECTION_WORDS, a section being everything from one
  `## ` heading to the next `## ` heading or the end of the file (its `###` subsections
  included; the text before the first `## ` heading is a section too).
- Every link to `#anchor` in README.md, docs/DESIGN.md or docs/DESIGN-NOTES.md, and to
  `DESIGN-NOTES.md#anchor` or `DESIGN.md#anchor`, names a heading of that file, by the anchor a
  Markdown renderer gives it (lower case, punctuation but hyphens dropped, spaces as hyphens,
  a repeated heading numbered -1, -2, ...). test_references checks the files and quoted sections.
"""
import os
import re
import unittest

SOURCE_DIR = (os.environ.get("VISCACHE_SOURCE_DIR")
              or os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")))

README_WORDS = 600
PARAGRAPH_WORDS = 80
DESIGN_WORDS = 6000
SECTION_WORDS = 1500
ANCHORED = ("README.md", "docs/DESIGN.md", "docs/DESIGN-NOTES.md")

HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^ {0,3}(```|~~~)")
LINK = re.compile(r"\]\(([^)\s]*)#([^)\s]+)\)")


def read(path):
    with open(os.path.join(SOURCE_DIR, path), encoding="utf-8") as f:
        return f.read()


def words(text):
    return len(text.encode("utf-8").split())


def unfenced_lines(text):
    """(line, in a code block?) for every line."""
    fenced = False
    for line in text.split("\n"):
        if FENCE.match(line):
            yield line, True
            fenced = not fenced
        else:
            yield line, fenced


def sections(text):
    """[(heading, text)] split at every `## ` heading outside code; the first is the preamble."""
    out = [["(before the first ## heading)", []]]
    for line, fenced in unfenced_lines(text):
        m = HEADING.match(line)
        if not fenced and m and len(m.group(1)) == 2:
            out.append([m.group(2), []])
        out[-1][1].append(line)
    return [(name, "\n".join(lines)) for name, lines in out]


def paragraphs(text):
    """The prose blocks between blank lines: no table, list, heading, HTML comment or code."""
    blocks, current = [], []
    for line, fenced in unfenced_lines(text + "\n"):
        if fenced or FENCE.match(line):
            current = []
            continue
        if line.strip():
            current.append(line)
            continue
        if current and not re.match(r"^\s*([|#>]|- |\d+\. |<!--)", current[0]):
            blocks.append(" ".join(current))
        current = []
    return blocks


def anchor(heading):
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = re.sub(r"[`*]", "", text).strip().lower()
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(text):
    found, seen = set(), {}
    for line, fenced in unfenced_lines(text):
        m = HEADING.match(line)
        if m and not fenced:
            base = anchor(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            found.add(base if n == 0 else f"{base}-{n}")
    return found


class DocLengths(unittest.TestCase):
    def test_the_readme_is_short(self):
        text = read("README.md")
        self.assertLessEqual(words(text), README_WORDS, "README.md: words (as `wc -w` counts them)")
        long = [f"{words(p)} words: {p[:80]}..." for p in paragraphs(text) if words(p) > PARAGRAPH_WORDS]
        self.assertEqual(long, [], f"README.md paragraphs over {PARAGRAPH_WORDS} words")

    def test_the_design_decisions_are_short(self):
        text = read("docs/DESIGN.md")
        self.assertLessEqual(words(text), DESIGN_WORDS,
                             "docs/DESIGN.md: words; measurements and derivations go to docs/DESIGN-NOTES.md")
        long = [f"{name}: {words(body)}" for name, body in sections(text) if words(body) > SECTION_WORDS]
        self.assertEqual(long, [], f"docs/DESIGN.md sections over {SECTION_WORDS} words")

    def test_the_design_has_contents_and_every_decision_links_its_notes(self):
        text = read("docs/DESIGN.md")
        toc = {target for doc, target in LINK.findall(text) if doc == ""}
        for name, _ in sections(text)[1:]:
            self.assertIn(anchor(name), toc, f"docs/DESIGN.md's contents lack \"{name}\"")
        for name, body in sections(text)[1:]:
            self.assertIn("DESIGN-NOTES.md", body, f"docs/DESIGN.md, \"{name}\": no link to its notes")

    def test_every_anchor_link_names_a_heading(self):
        headings = {path: anchors(read(path)) for path in ANCHORED}
        dangling = []
        for path in ANCHORED:
            for line_number, line in enumerate(read(path).split("\n"), 1):
                for doc, target in LINK.findall(line):
                    if doc == "":
                        linked = path
                    else:
                        linked = os.path.normpath(os.path.join(os.path.dirname(path), doc)).replace(os.sep, "/")
                    if linked in headings and target not in headings[linked]:
                        dangling.append(f"{path}:{line_number}: {doc}#{target}")
        self.assertEqual(dangling, [], "links to anchors no heading has")

    def test_the_counts_see_the_docs(self):
        # A check that reads nothing passes everything.
        self.assertGreater(words(read("docs/DESIGN.md")), 1000)
        self.assertGreater(len(sections(read("docs/DESIGN.md"))), 10)
        self.assertGreater(len(anchors(read("docs/DESIGN-NOTES.md"))), 100)
        self.assertGreater(len(paragraphs(read("README.md"))), 3)


if __name__ == "__main__":
    unittest.main()
