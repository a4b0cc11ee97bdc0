#!/usr/bin/env python3
"""Refresh the generated tables inside docs/RESULTS.md from docs/results/figN.md.

RESULTS.md carries every figure's table (the output of `uavrelay plot`) between the heading
"### Table: Fig. 3" and the heading "## Raw results"; this rewrites that span from the
committed figN.md files (N = 3..11, headings "### Fig. N" become "### Table: Fig. N"), so
that the prose above it and the tables never disagree with the rows.

    scripts/embed_tables.py docs/RESULTS.md docs/results
"""
import os
import sys

FIRST = "### Table: Fig. 3"
END = "## Raw results"


def tables(results_dir):
    parts = []
    for n in range(3, 12):
        with open(os.path.join(results_dir, f"fig{n}.md")) as f:
            text = f.read()
        if not text.startswith("### Fig."):
            raise ValueError(f"fig{n}.md: expected a '### Fig.' heading first")
        parts.append(text.replace("### Fig.", "### Table: Fig.", 1).rstrip("\n") + "\n\n")
    return "".join(parts)


def embed(results_md, results_dir):
    with open(results_md) as f:
        text = f.read()
    start, end = text.find(FIRST), text.find(END)
    if start < 0 or end < start:
        raise ValueError(f"{results_md}: no '{FIRST}' ... '{END}' span")
    new = text[:start] + tables(results_dir) + text[end:]
    tmp = results_md + ".tmp"
    with open(tmp, "w") as f:
        f.write(new)
    os.replace(tmp, results_md)
    return new != text


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print("usage: embed_tables.py RESULTS.md RESULTS_DIR", file=sys.stderr)
        return 2
    try:
        changed = embed(argv[0], argv[1])
    except (OSError, ValueError) as err:
        print(f"embed_tables: {err}", file=sys.stderr)
        return 1
    print(f"embed_tables: {argv[0]} {'updated' if changed else 'unchanged'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
