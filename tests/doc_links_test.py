#!/usr/bin/env python3
"""Every relative link of radcam's markdown (README.md, docs/, the folders' READMEs, models/)
points at a file that exists, and every #anchor at a heading of that file (GitHub's anchors:
lower case, punctuation dropped, spaces as hyphens). Docs move (docs/experiments/); a link left
behind would send a newcomer nowhere.

    doc_links_test.py ROOT
"""
import glob
import os
import re
import sys


def slug(title):
    title = re.sub(r"[^\w\- ]", "", title.strip().lower())
    return title.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        found, fenced = set(), False
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith("```"):
                    fenced = not fenced
                m = re.match(r"^(#+) (.*)$", line)
                if m and not fenced:
                    found.add(slug(m.group(2)))
        cache[path] = found
    return cache[path]


def main(root):
    os.chdir(root)
    files = sorted(set(glob.glob("docs/**/*.md", recursive=True) + glob.glob("*.md") +
                       glob.glob("*/README.md") + glob.glob("*/*/README.md")))
    bad = []
    for f in files:
        with open(f, encoding="utf-8") as handle:
            text = re.sub(r"```.*?```", "", handle.read(), flags=re.S)  # code is not a link
        for m in re.finditer(r"\]\(([^)\s]+)\)", text):
            target = m.group(1)
            if re.match(r"^(https?:|mailto:)", target):
                continue
            path, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(f), path)) if path else f
            if not os.path.exists(resolved):
                bad.append(f"{f}: link to {target}: no such file ({resolved})")
            elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
                bad.append(f"{f}: link to {target}: {resolved} has no heading #{anchor}")
    for b in bad:
        print(b)
    print(f"{len(files)} files, {len(bad)} broken links")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
