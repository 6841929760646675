#!/usr/bin/env python3
"""Checks that the documentation stands alone: users have only the repository.

Usage: python3 scripts/check_docs.py [SOURCE_DIR]   (CTest `docs.links`)

1. No file of the repository cites the design notes that live outside it (the design, style and
   review notes of the development team, or anything under ../shared).
2. In README.md and docs/**/*.md, every relative Markdown link [text](target) resolves to a
   file or folder inside the repository, and a `#anchor` on a Markdown target names one of its
   headings (GitHub's anchor rules).
3. In the same files, every path written as `docs/....md` (or `<name>.md` with a section, as in
   INTERPRETATIONS.md "Robot") exists, and the quoted section is one of its headings.
4. A code block after a line `<!-- quoted from FILE ... -->` is a quotation: each of its
   non-empty lines occurs in FILE (leading spaces ignored), so the quote cannot drift from the
   code it quotes.

Prints one line per problem (FILE:LINE: what) and exits 1 when there is any.
"""
import os
import re
import subprocess
import sys

# Split so that this file does not match itself.
FORBIDDEN = re.compile(r"\b(DESIGN|STYLE|REVIEW)\.md\b|\.\./shared\b")
SKIP_SUFFIXES = (".png", ".svg", ".ctkm", ".csv", ".json", ".gz", ".lock")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
DOC_PATH = re.compile(r"(?<![\w/.-])((?:docs|data|src|tests|scripts|viewer|examples)/[\w./-]+\.md)\b")
QUOTED = re.compile(r"<!-- quoted from (\S+)")
SECTION = re.compile(r"(?<![\w/.-])([\w/.-]+\.md)\s+\"([^\"]+)\"")


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files"], check=True, capture_output=True,
                             text=True).stdout
        return [f for f in out.splitlines() if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not x.startswith(".") and not x.startswith("build")
                       and x != "node_modules"]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
        return files


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def headings(path):
    out = []
    in_code = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
            elif not in_code and line.startswith("#"):
                out.append(line.lstrip("#").strip())
    return out


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    problems = []
    files = tracked_files(root)
    self_path = os.path.relpath(os.path.abspath(__file__), root)
    for rel in files:
        if rel == self_path or rel.endswith(SKIP_SUFFIXES):
            continue
        path = os.path.join(root, rel)
        try:
            with open(path, encoding="utf-8") as f:
                lines = f.readlines()
        except (UnicodeDecodeError, OSError):
            continue
        for n, line in enumerate(lines, 1):
            if FORBIDDEN.search(line):
                problems.append(f"{rel}:{n}: cites a file outside the repository: {line.strip()}")

    docs = [f for f in files if f == "README.md" or (f.startswith("docs/") and f.endswith(".md"))]
    for rel in docs:
        path = os.path.join(root, rel)
        here = os.path.dirname(path)
        in_code = False
        quoted = None  # (file, its lines) while inside a quotation's code block
        pending = None  # the file named by the last quotation marker
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
        for n, line in enumerate(lines, 1):
            if line.startswith("```"):
                in_code = not in_code
                quoted = None
                if in_code and pending:
                    source = os.path.join(root, pending)
                    if os.path.isfile(source):
                        with open(source, encoding="utf-8") as q:
                            quoted = (pending, {s.strip() for s in q})
                    else:
                        problems.append(f"{rel}:{n}: quotes a missing file: {pending}")
                pending = None
                continue
            if in_code:
                if quoted and line.strip() and line.strip() not in quoted[1]:
                    problems.append(f"{rel}:{n}: not in {quoted[0]}: {line.strip()}")
                continue
            mark = QUOTED.search(line)
            if mark:
                pending = mark.group(1)
            for target in LINK.findall(line):
                if re.match(r"[a-z]+:", target):
                    continue  # http:, https:, mailto:
                file_part, _, anchor = target.partition("#")
                dest = os.path.normpath(os.path.join(here, file_part)) if file_part else path
                if not dest.startswith(root + os.sep) and dest != root:
                    problems.append(f"{rel}:{n}: link outside the repository: {target}")
                    continue
                if not os.path.exists(dest):
                    problems.append(f"{rel}:{n}: broken link: {target}")
                    continue
                if anchor and dest.endswith(".md"):
                    if anchor not in {slug(h) for h in headings(dest)}:
                        problems.append(f"{rel}:{n}: no heading '#{anchor}' in "
                                        f"{os.path.relpath(dest, root)}")
            for p in DOC_PATH.findall(line):
                if not os.path.exists(os.path.join(root, p)):
                    problems.append(f"{rel}:{n}: no such file: {p}")
            for name, section in SECTION.findall(line):
                candidates = [os.path.join(root, name), os.path.join(here, name),
                              os.path.join(root, "docs", name)]
                dest = next((c for c in candidates if os.path.isfile(c)), None)
                if dest is None:
                    problems.append(f"{rel}:{n}: no such file: {name}")
                    continue
                wanted = section.lower()
                if not any(h.lower().startswith(wanted) for h in headings(dest)):
                    problems.append(f"{rel}:{n}: no section \"{section}\" in "
                                    f"{os.path.relpath(dest, root)}")
    for p in problems:
        print(p)
    if problems:
        print(f"check_docs: {len(problems)} problem(s)")
        return 1
    print(f"check_docs: {len(files)} files, {len(docs)} documents: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
