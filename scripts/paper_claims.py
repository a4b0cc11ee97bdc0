#!/usr/bin/python3
"""The paper's claims, figure by figure, beside our numbers (docs/RESULTS.md).

    /usr/bin/python3 scripts/paper_claims.py [--results DIR] [--out FILE.md]

Reads DIR/figN.csv (default docs/results: the committed raw rows of every sweep) and prints,
for every claim the paper makes in Section V (docs/PAPER.md), the points it is about: mean ± 95 %
CI over the seeds (n), computed exactly as `uavrelay plot` computes its tables
(scripts/plot_sweep.py: a run without a certified plan counts as 0 when it is
no-feasible-start and is left out otherwise). A figure whose CSV is missing is reported as not
run; a point without rows as "-". The verdicts are in RESULTS.md: this script gives the numbers
they rest on, so that anyone can recompute them from the committed rows.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_sweep import bound_value, mean_ci, row_value  # noqa: E402  (one definition of a point's mean and bound)


def load(results, figure):
    path = os.path.join(results, f"{figure}.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def same_x(a, b):
    try:
        return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))
    except ValueError:
        return a == b


def point(rows, column, x=None, curve=None, label=None):
    """(mean, ci, n) of `column` over the rows of one point."""
    sel = [r for r in rows
           if (x is None or same_x(r["x"], x)) and (curve is None or r["curve"] == curve)
           and (label is None or r["label"] == label)]
    values = [v for v in (row_value(r, column) for r in sel) if v is not None]
    if not values:
        return None
    mean, ci = mean_ci(values)
    return mean, ci, len(values)


def fmt(p, unit=""):
    if p is None:
        return "-"
    mean, ci, n = p
    digits = 0 if abs(mean) >= 100 else 1
    return f"{mean:.{digits}f} ± {ci:.{digits}f}{unit} (n {n})"


def xs_of(rows):
    return sorted({float(r["x"]) for r in rows if r["x"] != ""})


# Every claim: (figure, the paper's words, [(what, paper's number or "", callable(rows) -> text)]).
def claims():
    pct = "served_percent"
    thr = "served_throughput_mbit"
    tot = "total_throughput_mbit"
    out = []

    def at(column, unit="", **where):
        return lambda rows: fmt(point(rows, column, **where), unit)

    def first_full(curve, label):
        def f(rows):
            for x in xs_of(rows):
                p = point(rows, pct, x=x, curve=curve, label=label)
                if p and p[0] >= 100 - 1e-9:
                    return f"C = {x:g}"
            return "never"
        return f

    def bound_at(column, **where):
        def f(rows):
            sel = [r for r in rows if all(
                (same_x(r[k], v) if k == "x" else r[k] == v) for k, v in where.items())]
            by_seed = {}  # one bound per seed: every scheme of a drop has the same scenario
            for r in sel:
                v = bound_value(r, column)
                if v is not None:
                    by_seed[r["seed"]] = v
            if not by_seed:
                return "-"
            mean, ci = mean_ci(list(by_seed.values()))
            return fmt((mean, ci, len(by_seed)))
        return f

    out.append(("fig4", "FD reaches 100 % at C = 800; BFD2 beats BFD1 at r_thresh 0.5, loses at 1.2", [
        ("FD % at C 800, r 0.5", "100", at(pct, " %", x=800, curve="r0.5", label="FD")),
        ("FD % at C 800, r 1.2", "100", at(pct, " %", x=800, curve="r1.2", label="FD")),
        ("first C with FD at 100 %, r 0.5", "800", first_full("r0.5", "FD")),
        ("first C with FD at 100 %, r 1.2", "800", first_full("r1.2", "FD")),
        ("BFD1 % over all C, r 0.5", "below BFD2", at(pct, " %", curve="r0.5", label="BFD1")),
        ("BFD2 % over all C, r 0.5", "above BFD1", at(pct, " %", curve="r0.5", label="BFD2")),
        ("BFD1 % over all C, r 1.2", "above BFD2", at(pct, " %", curve="r1.2", label="BFD1")),
        ("BFD2 % over all C, r 1.2", "below BFD1", at(pct, " %", curve="r1.2", label="BFD2")),
        ("upper bound % at C 800, r 0.5", "", bound_at(pct, x="800", curve="r0.5")),
    ]))
    out.append(("fig5", "HD 85 % at P_U 20 dBm, C 800; at C 500: HD 85 %, BHD1 < 15 %, BHD2 35 %", [
        ("HD % at C 800, P_U 20", "85", at(pct, " %", x=800, curve="PU20", label="HD")),
        ("HD % at C 500, P_U 20", "85", at(pct, " %", x=500, curve="PU20", label="HD")),
        ("BHD1 % at C 500, P_U 20", "< 15", at(pct, " %", x=500, curve="PU20", label="BHD1")),
        ("BHD2 % at C 500, P_U 20", "35", at(pct, " %", x=500, curve="PU20", label="BHD2")),
        ("HD, paper schedule, % at C 500", "85", at(pct, " %", x=500, curve="PU20-paper", label="HD")),
        ("HD, paper schedule, % at C 800", "85", at(pct, " %", x=800, curve="PU20-paper", label="HD")),
        ("upper bound % at C 500, P_U 20", "", bound_at(pct, x="500", curve="PU20")),
        ("upper bound % at C 800, P_U 20", "", bound_at(pct, x="800", curve="PU20")),
    ]))
    rows6 = []
    for c in ["e40-45", "e45-50", "e50-55", "e55-60", "e60-65", "e65-70"]:
        for mode in ["FD", "HD"]:
            rows6.append((f"{mode} % over all C, e_k {c[1:]}", "grows as e_k falls", at(pct, " %", curve=c, label=mode)))
    for mode in ["FD", "HD"]:
        for x in [600, 1000]:
            rows6.append((f"{mode} % at C {x}, e_k 40-45", "100", at(pct, " %", x=x, curve="e40-45", label=mode)))
        rows6.append((f"{mode}, paper schedule, % at C 600, e_k 40-45", "100",
                      at(pct, " %", x=600, curve="e40-45-paper", label=mode)))
    out.append(("fig6", "served % grows as the deadlines come earlier; with e_k in [40, 45] and C >= 600 both serve all",
                rows6))
    out.append(("fig7", "S_k in [10, 30], C 400: FD 85 %, HD 40 %; with S_k in [1, 10] both saturate", [
        ("FD % at C 400, S_k 10-30", "85", at(pct, " %", x=400, curve="S10-30", label="FD")),
        ("HD % at C 400, S_k 10-30", "40", at(pct, " %", x=400, curve="S10-30", label="HD")),
        ("upper bound FD % at C 400, S_k 10-30", "", bound_at(pct, x="400", curve="S10-30", duplex="fd")),
        ("upper bound HD % at C 400, S_k 10-30", "", bound_at(pct, x="400", curve="S10-30", duplex="hd")),
        ("FD % over all C, S_k 1-10", "100", at(pct, " %", curve="S1-10", label="FD")),
        ("HD % over all C, S_k 1-10", "100", at(pct, " %", curve="S1-10", label="HD")),
    ]))
    rows8 = []
    for c in ["S10-30", "S30-50", "S50-70"]:
        for x in [10, 25, 40]:
            for mode in ["FD", "HD"]:
                rows8.append((f"{mode} % at K {x}, S_k {c[1:]}", "falls with K; FD above HD",
                              at(pct, " %", x=x, curve=c, label=mode)))
    out.append(("fig8", "served % falls as K grows; FD above HD", rows8))
    rows9 = []
    for x in [12, 16, 20, 22, 26]:
        for mode in ["FD", "HD"]:
            rows9.append((f"{mode} % at P_U {x}, e_k 40-50", "HD = FD from 22; FD ahead below",
                          at(pct, " %", x=x, curve="e40-50", label=mode)))
    out.append(("fig9", "HD equals FD from P_U >= 22 dBm with e_k in [40, 50]; below that FD is ahead", rows9))
    paper10 = {"FD": "788", "BFD1": "< 131", "BFD2": "230", "HD": "537", "BHD1": "372", "BHD2": "140"}
    rows10 = [(f"{m} Mbit at x 700", v, at(thr, "", x=700, curve="default", label=m)) for m, v in paper10.items()]
    rows10 += [(f"{m}, paper schedule, Mbit at x 700", paper10[m], at(thr, "", x=700, curve="paper-schedule", label=m))
               for m in ["FD", "HD"]]
    rows10 += [(f"throughput bound {d.upper()} at x 700", "", bound_at(thr, x="700", curve="default", duplex=d))
               for d in ["fd", "hd"]]
    out.append(("fig10", "at x = 700: FD 788, BFD1 < 131, BFD2 230, HD 537, BHD1 372, BHD2 140 Mbit", rows10))
    rows11 = []
    for x in [5e6, 15e6, 30e6]:
        for m in ["FD", "BFD1", "BFD2", "HD", "BHD1", "BHD2"]:
            rows11.append((f"{m} Mbit at B {x / 1e6:g} MHz", "grows with B; FD well above HD", at(tot, "", x=x, label=m)))
    out.append(("fig11", "all grow with B; FD well above HD", rows11))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results"),
                    help="directory of figN.csv (default docs/results)")
    ap.add_argument("--out", help="write the Markdown here instead of stdout")
    args = ap.parse_args()
    lines = []
    for figure, said, items in claims():
        rows = load(args.results, figure)
        lines += [f"### {figure}: {said}", ""]
        if rows is None:
            lines += [f"{figure}.csv not found in {args.results}: not run.", ""]
            continue
        seeds = sorted({int(r["seed"]) for r in rows})
        lines += [f"{len(rows)} runs, seeds {seeds[0]}-{seeds[-1]}." if seeds else "no runs.", "",
                  "| point | paper | ours: mean ± 95 % CI (n) |", "|---|---|---|"]
        for what, paper, value in items:
            lines.append(f"| {what} | {paper} | {value(rows)} |")
        lines.append("")
    text = "\n".join(lines)
    if args.out:
        tmp = args.out + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, args.out)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
