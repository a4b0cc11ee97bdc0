#!/usr/bin/env python3
"""Rebuild a resumable sweep directory from committed rows (docs/results/figN.csv).

The committed table holds every finished run of a figure; the sweep directory it came from
lives outside git. This writes DIR/runs/<run_id>/result.json for each row, so that
`uavrelay sweep EXPERIMENT -o DIR --seeds N` on another machine skips those runs and runs
only the missing ones (the solver is deterministic, so rerunning them would give the same
rows). Plans are not in the table, so a restored run has no plan.json; a file `restored`
in its directory tells the sweep to keep it anyway.

    scripts/restore_sweep.py docs/results/fig5.csv /work/sweeps/fig5

Refuses a DIR that already holds runs, and a table whose run ids repeat or are unsafe as
directory names.
"""
import argparse
import csv
import json
import os
import re
import sys
import tempfile

SAFE_RUN_ID = re.compile(r"^[A-Za-z0-9_.=+-]+$")


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if reader.fieldnames is None or "run_id" not in reader.fieldnames:
            raise ValueError(f"{path}: no run_id column (not a results table)")
        rows = list(reader)
    seen = set()
    for i, row in enumerate(rows, start=2):
        run_id = row["run_id"]
        if not SAFE_RUN_ID.match(run_id) or run_id in (".", ".."):
            raise ValueError(f"{path}:{i}: run_id {run_id!r} is not a safe directory name")
        if run_id in seen:
            raise ValueError(f"{path}:{i}: run_id {run_id!r} appears twice")
        seen.add(run_id)
    return rows


def write_atomic(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".tmp-")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def restore(table, out_dir):
    rows = read_rows(table)
    runs = os.path.join(out_dir, "runs")
    if os.path.isdir(runs) and os.listdir(runs):
        raise ValueError(f"{out_dir}: already holds runs; restore into an empty directory")
    os.makedirs(runs, exist_ok=True)
    for row in rows:
        # Every value as the table's text: the reader takes text for numbers and booleans,
        # and an empty cell for an absent value (served, the bounds).
        result = {column: value for column, value in row.items() if column != "served_percent"}
        result["message"] = "restored from " + os.path.basename(table)
        run_dir = os.path.join(runs, row["run_id"])
        os.makedirs(run_dir, exist_ok=True)
        # The marker first, then result.json: the sweep keeps a certified run without a
        # plan.json only when it is marked as restored.
        write_atomic(os.path.join(run_dir, "restored"), f"restored from {table}\n")
        write_atomic(os.path.join(run_dir, "result.json"), json.dumps(result, indent=1) + "\n")
    return len(rows)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("table", help="a results table (results.csv or docs/results/figN.csv)")
    parser.add_argument("dir", help="the sweep directory to create")
    args = parser.parse_args(argv)
    try:
        n = restore(args.table, args.dir)
    except (OSError, ValueError) as err:
        print(f"restore_sweep: {err}", file=sys.stderr)
        return 1
    print(f"restore_sweep: {n} runs from {args.table} into {args.dir}/runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
