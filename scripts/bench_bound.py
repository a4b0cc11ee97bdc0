#!/usr/bin/python3
"""Bench of the upper bound (docs/BOUND.md): its CPU time, and how close solve gets to it.

    /usr/bin/python3 scripts/bench_bound.py BUILD_DIR [--seeds R] [--gap-table] [--out FILE.md]

Table 1 (always): for each size, `uavrelay bound SCENARIO --duplex D --json` on R generated
scenarios (seeds 1..R): the MEDIAN CPU seconds of the bound process (user + system, from
getrusage of the child), the median wall seconds, the methods reported and the bounds.
Sizes: paper-default (K 20, N 70) and fig10 with area 800, K 100, N 300 (also with Figure 4's
rate threshold, 1.2 Mbit/s, which adds the uplink-share columns).

Table 2 (--gap-table): `uavrelay solve --quiet` (max-served, SCA, the bound on) against the
bound: paper-default seeds 1-10, fig3 and fig7 seed 1, and a cache-limited case
(paper-default, C = 150 Mbit, seeds 1-3), each in FD and HD: served / bound and the status.
This takes a few seconds per solve.

Every scenario and plan is written under BUILD_DIR/bench/bound-runs/. Exit 1 when a command
fails.
"""
import argparse
import json
import os
import re
import resource
import statistics
import subprocess
import sys
import time

SIZES = [
    ("paper-default K 20 N 70", "paper-default", []),
    ("fig10 area 800 K 100 N 300", "fig10", ["--set", "area=800", "--set", "K=100", "--set", "N=300"]),
    ("same, r_thresh 1.2 Mbit/s", "fig10",
     ["--set", "area=800", "--set", "K=100", "--set", "N=300", "--set", "rate_threshold_mbps=1.2"]),
]
GAP_CASES = (
    [(f"paper-default seed {s}", "paper-default", s, []) for s in range(1, 11)]
    + [("fig3 seed 1", "fig3", 1, []), ("fig7 seed 1", "fig7", 1, [])]
    + [(f"paper-default C 150 seed {s}", "paper-default", s, ["--set", "cache_mbit=150"]) for s in range(1, 4)]
)


def run(cmd):
    """Runs cmd; returns (stdout, cpu seconds of the child, wall seconds)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        print(f"bench_bound.py: {' '.join(cmd)} exited {proc.returncode}:\n{proc.stderr}", file=sys.stderr)
        sys.exit(1)
    return proc.stdout, cpu, wall


def generate(cli, runs, name, preset, seed, sets):
    path = os.path.join(runs, f"{name}.json")
    run([cli, "generate", "--preset", preset, "--seed", str(seed), *sets, "-o", path])
    return path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--gap-table", action="store_true")
    ap.add_argument("--out")
    a = ap.parse_args()
    if a.seeds < 1:
        print("bench_bound.py: --seeds must be >= 1", file=sys.stderr)
        sys.exit(2)
    cli = os.path.join(a.build, "uavrelay")
    if not os.access(cli, os.X_OK):
        print(f"bench_bound.py: {cli}: not an executable (build first)", file=sys.stderr)
        sys.exit(2)
    runs = os.path.join(a.build, "bench", "bound-runs")
    os.makedirs(runs, exist_ok=True)

    lines = [f"Bound time, median over seeds 1..{a.seeds} (CPU s = user + system of the bound process):", "",
             "| scenario | duplex | median CPU s | median wall s | max CPU s | methods | bounds |",
             "|---|---|---|---|---|---|---|"]
    for label, preset, sets in SIZES:
        paths = [generate(cli, runs, f"{preset}-{len(sets)}-seed{s}", preset, s, sets) for s in range(1, a.seeds + 1)]
        for duplex in ("fd", "hd"):
            cpus, walls, methods, bounds = [], [], [], []
            for p in paths:
                out, cpu, wall = run([cli, "bound", p, "--duplex", duplex, "--json"])
                j = json.loads(out)
                cpus.append(cpu)
                walls.append(wall)
                methods.append(j["method"])
                bounds.append(f"{j['upper_bound']}/{j['devices']}")
            counts = {m: methods.count(m) for m in sorted(set(methods))}
            lines.append(f"| {label} | {duplex.upper()} | {statistics.median(cpus):.2f} | {statistics.median(walls):.2f} | "
                         f"{max(cpus):.2f} | {', '.join(f'{m} x{c}' for m, c in counts.items())} | {' '.join(bounds)} |")
            print(lines[-1], flush=True)

    if a.gap_table:
        lines += ["", "Served (SCA max-served, certified) / upper bound:", "",
                  "| case | FD served / bound | FD status | HD served / bound | HD status | bound wall s (FD, HD) |",
                  "|---|---|---|---|---|---|"]
        for label, preset, seed, sets in GAP_CASES:
            name = re.sub(r"[^A-Za-z0-9]+", "-", label)
            path = generate(cli, runs, name, preset, seed, sets)
            cells, times = [], []
            for duplex in ("fd", "hd"):
                out, _, _ = run([cli, "solve", path, "--duplex", duplex, "--quiet", "-o",
                                 os.path.join(runs, f"{name}.{duplex}.plan.json")])
                served = re.search(r"^served\s+(\d+) / (\d+)", out, re.M)
                bound = re.search(r"^upper bound\s+(\d+) \(gap (-?\d+); ([a-z-]+), ([0-9.]+) s\)", out, re.M)
                status = re.search(r"^status\s+(\S+)", out, re.M)
                if not (served and bound and status):
                    print(f"bench_bound.py: cannot read the solve summary of {path}:\n{out}", file=sys.stderr)
                    sys.exit(1)
                cells += [f"{served.group(1)} / {bound.group(1)}", status.group(1)]
                times.append(bound.group(4))
            lines.append(f"| {label} | " + " | ".join(cells) + f" | {', '.join(times)} |")
            print(lines[-1], flush=True)

    text = "\n".join(lines) + "\n"
    print()
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
