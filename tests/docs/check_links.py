"""Checks every relative link of README.md and docs/*.md.

For each Markdown link or image `[text](target)` outside code, with a
relative target (not http:, https:, mailto:): the file must exist (relative
to the page), and a `#anchor` must name a heading of the target page, by
GitHub's rule (lower case, punctuation other than '-' and '_' dropped,
spaces as '-', a repeated heading suffixed -1, -2, ...) or an explicit
`{#id}` of a heading. A link to `#anchor` alone refers to the page itself.

Usage:
    check_links.py ROOT               check ROOT/README.md and ROOT/docs/*.md
    check_links.py --self-test ROOT   show that broken links are caught, on
                                      modified texts of those pages
"""
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
EXPLICIT = re.compile(r"\{#([A-Za-z0-9_\-]+)\}\s*$")


def prose_lines(text):
    """The lines outside fenced code blocks, with inline code blanked."""
    fence = None
    for number, line in enumerate(text.split("\n"), 1):
        stripped = line.lstrip()
        if fence:
            if stripped.startswith(fence):
                fence = None
            continue
        if stripped.startswith("```") or stripped.startswith("~~~"):
            fence = stripped[:3]
            continue
        if line.startswith("    ") and not stripped.startswith(("-", "*", "|")) and stripped:
            # An indented code block (the pages use them for commands).
            continue
        yield number, re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), line)


def github_anchor(title):
    title = re.sub(r"`", "", title)
    title = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", title)  # a link's text only
    title = title.strip().lower()
    title = re.sub(r"[^\w\- ]", "", title)
    return title.replace(" ", "-")


def anchors_of(path, text=None):
    out, seen = set(), {}
    fence = None
    for line in (text or open(path, encoding="utf-8").read()).split("\n"):
        stripped = line.lstrip()
        if fence:
            if stripped.startswith(fence):
                fence = None
            continue
        if stripped.startswith("```") or stripped.startswith("~~~"):
            fence = stripped[:3]
            continue
        m = HEADING.match(line)
        if not m:
            continue
        title = m.group(2)
        explicit = EXPLICIT.search(title)
        if explicit:
            out.add(explicit.group(1))
            title = title[: explicit.start()].strip()
        a = github_anchor(title)
        n = seen.get(a, 0)
        seen[a] = n + 1
        out.add(a if n == 0 else f"{a}-{n}")
    return out


def pages(root):
    found = [os.path.join(root, "README.md")]
    docs = os.path.join(root, "docs")
    found += sorted(os.path.join(docs, f) for f in os.listdir(docs) if f.endswith(".md"))
    return [p for p in found if os.path.exists(p)]


def check(root, overrides=None, quiet=False):
    """Returns the broken links; `overrides` maps a page's path to the text
    to check instead of the file's."""
    overrides = overrides or {}
    problems, links = [], 0
    cache = {}
    for page in pages(root):
        text = overrides.get(page) or open(page, encoding="utf-8").read()
        rel_page = os.path.relpath(page, root)
        for number, line in prose_lines(text):
            for m in LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.\-]*:", target, re.I):
                    continue  # http:, https:, mailto:, ...
                links += 1
                where = f"{rel_page}:{number}: link '{target}'"
                path, _, anchor = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
                if not os.path.exists(dest):
                    problems.append(f"{where}: no such file {os.path.relpath(dest, root)}")
                    continue
                if anchor and dest.endswith(".md"):
                    if dest not in cache:
                        cache[dest] = anchors_of(dest, overrides.get(dest))
                    if anchor not in cache[dest]:
                        problems.append(f"{where}: no heading with anchor #{anchor} in {os.path.relpath(dest, root)}")
    if not quiet:
        for p in problems:
            print(p)
        print(f"{links} relative links in {len(pages(root))} pages, {len(problems)} broken")
    return problems


def self_test(root):
    """Breaks one link at a time in the pages' text (in memory) and expects
    exactly that link to be reported."""
    if check(root):
        sys.exit("the unmodified pages must pass")
    cases = {
        "missing file": ("docs/model.md", "See [the spec](no-such-page.md).", "no-such-page.md"),
        "missing anchor in another page": ("docs/model.md", "See [it](formats.md#no-such-section).", "#no-such-section"),
        "missing anchor in the page itself": ("README.md", "See [above](#no-such-heading).", "#no-such-heading"),
        "missing image": ("README.md", "![plot](docs/img/no-such-image.png)", "no-such-image.png"),
        "an existing link's anchor edited": ("docs/cli.md", None, "#the-monte-carlo-lerner"),
    }
    failures = []
    for what, (page, addition, needle) in cases.items():
        path = os.path.join(root, page)
        text = open(path, encoding="utf-8").read()
        if addition is None:
            assert "model.md#the-monte-carlo-learner" in text
            text = text.replace("model.md#the-monte-carlo-learner", "model.md#the-monte-carlo-lerner", 1)
        else:
            text += "\n" + addition + "\n"
        problems = check(root, {path: text}, quiet=True)
        caught = len(problems) == 1 and needle in problems[0]
        print(f"{what}: {'caught' if caught else 'NOT caught'}: {problems}")
        if not caught:
            failures.append(what)
    if failures:
        sys.exit("check_links.py missed: " + ", ".join(failures))
    print(f"all {len(cases)} broken links caught")
    return 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--self-test":
        sys.exit(self_test(sys.argv[2]))
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(1 if check(sys.argv[1]) else 0)
