#!/usr/bin/env python3
"""Checks eval/'s layering against the table in eval/README.md.

The table's rows name a library's folder and, in its last column, the
libraries it links. Every `#include "X.h"` in a folder must name a header of
the same folder or of a folder it links, directly or through the ones those
link; the links must have no cycle. Prints one line per problem, exit 1.
"""
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
EVAL = os.path.join(ROOT, "eval")


def read_table():
    links = {}
    for line in open(os.path.join(EVAL, "README.md"), encoding="utf-8"):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or not cells[0].startswith("`zoo_"):
            continue
        folder = re.sub(r"\[([^\]]+)\]\(.*\)", r"\1", cells[1]).strip("/")
        links[folder] = [c.strip() for c in cells[3].split(",")]
    return links


def reachable(links, start):
    seen, todo = set(), list(links.get(start, []))
    while todo:
        folder = todo.pop()
        if folder in seen:
            continue
        seen.add(folder)
        todo.extend(links.get(folder, []))
    return seen


def main():
    links = read_table()
    problems = []
    if not links:
        problems.append("eval/README.md: no library table found")
    for folder in links:
        if folder in reachable(links, folder):
            problems.append(f"eval/README.md: {folder} links itself through a cycle")
    owner = {}
    for folder in links:
        path = os.path.join(EVAL, folder)
        if not os.path.isdir(path):
            problems.append(f"eval/README.md: folder eval/{folder} does not exist")
            continue
        for name in os.listdir(path):
            owner[name] = folder
    for folder in links:
        allowed = reachable(links, folder) | {folder}
        path = os.path.join(EVAL, folder)
        for name in sorted(os.listdir(path)) if os.path.isdir(path) else []:
            if not name.endswith((".h", ".cpp")):
                continue
            for n, line in enumerate(open(os.path.join(path, name), encoding="utf-8"), 1):
                m = re.match(r'\s*#include "([^"]+)"', line)
                if not m or m.group(1) not in owner:
                    continue
                other = owner[m.group(1)]
                if other not in allowed:
                    problems.append(f"eval/{folder}/{name}:{n}: includes {m.group(1)} of "
                                    f"eval/{other}, which eval/README.md does not let "
                                    f"{folder} link")
    for p in problems:
        print(p)
    if not problems:
        print(f"eval/ layers: {len(links)} libraries, {len(owner)} files, no arrow against the table")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
