#!/usr/bin/python3
"""Draw one sweep's figure (docs/EXPERIMENTS.md) from DIR/results.csv and DIR/experiment.json.

    /usr/bin/python3 scripts/plot_sweep.py DIR [DIR ...] [--out OUTDIR] [--report FILE.md]
    (or: uavrelay plot DIR [DIR ...] [--out OUTDIR] [--report FILE.md])

Writes DIR/figures/<figure>.png, DIR/figures/<figure>-summary.csv (mean, 95 % CI, n per point)
and DIR/figures/<figure>.md (the same as a Markdown table, with what the paper reports) for
every DIR; copies the PNGs to OUTDIR and writes the Markdown of all DIRs, in order, to FILE.md
(a results report) when asked.

Line figures: the mean over seeds of the plot's y column at every x, with bars of the 95 %
confidence interval t(0.975, n - 1) * std / sqrt(n) (Student's t, sample std: at n = 3 the
factor is 4.30, not 1.96; no bar when n = 1). Points of several series that coincide (means
within 0.6 % of the y range) are drawn side by side, shifted a little along x, so that none
hides another; a point where a
run stopped on a time or iteration limit is ringed in red; legends sit outside the data. y is served_percent (served / K * 100),
served, served_throughput_mbit or total_throughput_mbit. A run without a certified plan counts
as 0 when its status is no-feasible-start (the method found no plan serving anyone); any other
run without a plan (crashed, killed-timeout, error, ...) is left out of the mean and counted
in the summary's "excluded" column.

Upper bound (docs/BOUND.md): the mean bound over seeds is drawn as a dashed curve beside the
scheme curves: upper_bound for the served columns, throughput_upper_bound_mbit (max-throughput
runs) for the throughput columns. One per scenario and duplex mode (the bound depends on the
scenario and the mode, not on the method or the solver settings, so a curve that changes only
the solver, like the paper's schedule, shares the bound of the first curve with its
generator settings), in the colour of that mode's first curve. The Markdown summary has the
bound as its own table and, last, the runs by status and the share that stopped on a time or
iteration limit.

Trajectory figures (Fig. 3): the FD and HD plans of the first seed over their scenario, drawn
by scripts/plot_plan.py.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ZERO_STATUSES = {"no-feasible-start"}
Y_LABELS = {
    "served_percent": "Served IoT devices (%)",
    "served": "Served IoT devices",
    "served_throughput_mbit": "Served throughput (Mbit)",
    "total_throughput_mbit": "Total throughput (Mbit)",
    "guaranteed": "Devices delivered with probability >= P",
    "expected_delivered_devices": "Devices delivered (mean under fading)",
    "expected_delivered_mbit": "Data delivered whole (Mbit, mean under fading)",
}
METHOD_ORDER = ["FD", "BFD1", "BFD2", "HD", "BHD1", "BHD2"]
LINESTYLES = ["-", "--", ":", "-.", (0, (5, 1)), (0, (3, 1, 1, 1))]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]


def fail(message, code=2):
    print(f"plot_sweep.py: {message}", file=sys.stderr)
    sys.exit(code)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        fail(f"{path}: cannot open: {e.strerror}")
    except json.JSONDecodeError as e:
        fail(f"{path}: not valid JSON ({e})")


# Numeric columns of results.csv (empty = not applicable); seed is always a whole number.
NUMBER_COLUMNS = ("x", "K", "M", "served", "served_percent", "served_throughput_mbit", "total_throughput_mbit",
                  "min_served", "upper_bound", "throughput_upper_bound_mbit", "guaranteed",
                  "expected_delivered_devices", "expected_delivered_mbit", "sca_iterations",
                  "subproblem_iterations", "ipopt_iterations", "solve_s", "wall_s")
# (ipopt_iterations: the name of subproblem_iterations in results written before it was renamed.)


def row_problem(row):
    """Why a results.csv row cannot be plotted ("" = it can): a garbage row names itself."""
    if None in row:
        return "more fields than the header has"
    missing = [c for c in ("run_id", "seed", "certified", "status") if row.get(c) is None]
    if missing:
        return f"fewer fields than the header has (no {', '.join(missing)})"
    try:
        int(row["seed"])
    except ValueError:
        return f"seed {row['seed']!r} is not a whole number"
    if row["certified"] not in ("true", "false"):
        return f"certified {row['certified']!r} is not true or false"
    for column in NUMBER_COLUMNS:
        text = row.get(column)
        if text in (None, ""):
            continue
        try:
            value = float(text)
        except ValueError:
            return f"{column} {text!r} is not a number"
        if not math.isfinite(value):
            return f"{column} {text!r} is not a finite number"
    return ""


def load_rows(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = []
            for row in reader:
                problem = row_problem(row)
                if problem:
                    fail(f"{path}: line {reader.line_num} (run {row.get('run_id')!r}): {problem}")
                rows.append(row)
            return rows
    except OSError as e:
        fail(f"{path}: cannot open: {e.strerror}")
    except csv.Error as e:
        fail(f"{path}: not a CSV table ({e})")


def row_value(row, column):
    """The row's y value, 0 for a no-feasible-start run, None when it is left out."""
    if row.get("certified") == "true":
        text = row.get(column, "")
        if column == "served_percent" and text == "":
            served, k = row.get("served", ""), row.get("K", "")
            if served and k and float(k) > 0:
                return 100.0 * float(served) / float(k)
        return float(text) if text != "" else None
    if row.get("status") in ZERO_STATUSES:
        return 0.0
    return None


BOUND_COLUMNS = {"served_percent": "upper_bound", "served": "upper_bound",
                 "served_throughput_mbit": "throughput_upper_bound_mbit",
                 "total_throughput_mbit": "throughput_upper_bound_mbit"}
LIMIT_STATUSES = {"time-limit", "iteration-limit", "killed-timeout"}
FAILED_STATUSES = {"crashed", "error", "subproblem-failed", "certification-failed"}


def bound_value(row, column):
    """The row's upper bound in the units of the plotted column, None when absent.

    Served columns use upper_bound (the served count); throughput columns use
    throughput_upper_bound_mbit, which bounds the total and hence the served throughput."""
    text = row.get(BOUND_COLUMNS.get(column, ""), "")
    if text in ("", None):
        return None
    if column != "served_percent":
        return float(text)
    k = row.get("K", "")
    return 100.0 * float(text) / float(k) if k and float(k) > 0 else None


def scenario_keys(experiment):
    """{curve name: key}: curves with the same generator settings share a scenario, so a bound.

    A curve that changes only the solver (the paper's schedule) gets the key of the first
    curve with its scenario, whose bound it shares."""
    keys, first = {}, {}
    for c in experiment.get("curves") or [{"name": ""}]:
        setting = json.dumps(c.get("set", {}), sort_keys=True)
        keys[c.get("name", "")] = first.setdefault(setting, c.get("name", ""))
    return keys


def bound_series(rows, column, panels_by, scenario_key):
    """{(panel, scenario curve, duplex): {x: [bounds]}} over the rows that carry one."""
    series = {}
    for row in rows:
        value = bound_value(row, column)
        if value is None:
            continue
        try:
            x = float(row["x"]) if row["x"] != "" else 0.0
        except ValueError:
            continue
        panel = {"duplex": row["duplex"].upper(), "method": row["label"], "curve": row["curve"]}.get(panels_by, "")
        key = (panel, scenario_key.get(row["curve"], row["curve"]), row["duplex"].upper())
        series.setdefault(key, {}).setdefault(x, {})[(row["seed"])] = value
    # One value per seed (every method of a seed has the same scenario, so the same bound).
    return {key: {x: list(v.values()) for x, v in by_x.items()} for key, by_x in series.items()}


# Student's t quantile t(0.975, df) for df = 1..30 (standard tables, 3 decimals).
T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
        2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
        2.045, 2.042]


def t_quantile_975(df):
    """t(0.975, df): the table up to 30, beyond it the Cornish-Fisher expansion around the normal
    quantile (error below 1e-3 from df 31 on)."""
    if df < 1:
        raise ValueError("a t quantile needs at least 1 degree of freedom")
    if df <= len(T975):
        return T975[df - 1]
    z = 1.959964
    return z + (z ** 3 + z) / (4 * df) + (5 * z ** 5 + 16 * z ** 3 + 3 * z) / (96 * df ** 2)


def coinciding_offsets(series, span, tolerance=0.0, share=0.012):
    """{key: {x: x offset}} for series given in drawing order as (key, [(x, mean), ...]): at
    every x, the series whose means there lie within `tolerance` of each other (and within 1e-9
    relative: equal) would hide each other, so they are spread by multiples of share * span
    around x, in drawing order; a point that coincides with none stays where it is."""
    by_x = {}
    for key, points in series:
        for x, mean in points:
            by_x.setdefault(x, []).append((key, mean))
    offsets = {key: {} for key, _ in series}
    for x, entries in by_x.items():
        clusters = []
        for key, mean in entries:
            for cluster in clusters:
                first = cluster[0][1]
                if (first != first and mean != mean) or abs(first - mean) <= max(
                        tolerance, 1e-9 * max(1.0, abs(first), abs(mean))):
                    cluster.append((key, mean))
                    break
            else:
                clusters.append([(key, mean)])
        for cluster in clusters:
            m = len(cluster)
            for j, (key, _) in enumerate(cluster):
                offsets[key][x] = (j - (m - 1) / 2.0) * share * span if m > 1 else 0.0
    return offsets


def limit_hits(rows, panels_by):
    """{(panel, curve, label): {x: runs that stopped on a time or iteration limit}}."""
    hits = {}
    for row in rows:
        if row.get("status") not in LIMIT_STATUSES:
            continue
        try:
            x = float(row["x"]) if row["x"] != "" else 0.0
        except ValueError:
            continue
        panel = {"duplex": row["duplex"].upper(), "method": row["label"], "curve": row["curve"]}.get(panels_by, "")
        by_x = hits.setdefault((panel, row["curve"], row["label"]), {})
        by_x[x] = by_x.get(x, 0) + 1
    return hits


def legend_outside(ax, location=None, below=False):
    """The legend outside the axes, never over the data: at their right, or below them (figures
    with several panels side by side), unless the experiment names a place."""
    if location:
        ax.legend(fontsize=8, loc=location)
    elif below:
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    else:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, frameon=False)


def mean_ci(values):
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    mean = sum(values) / n
    if n == 1:
        return mean, 0.0
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, t_quantile_975(n - 1) * math.sqrt(var) / math.sqrt(n)


def method_rank(label):
    return METHOD_ORDER.index(label) if label in METHOD_ORDER else len(METHOD_ORDER)


def curve_label_map(experiment):
    """{curve name: legend label} (the name when the curve has no label)."""
    return {c.get("name", ""): c.get("label", c.get("name", "")) for c in experiment.get("curves") or [{"name": ""}]}


def summarize(experiment, rows, column):
    """{(panel, curve, label): {x: (mean, ci, n, excluded)}} and the order of everything."""
    plot = experiment.get("plot", {})
    panels_by = plot.get("panels", "none")
    curves = experiment.get("curves") or [{"name": ""}]
    curve_names = [c.get("name", "") for c in curves]
    curve_labels = curve_label_map(experiment)
    groups = {}
    for row in rows:
        try:
            x = float(row["x"]) if row["x"] != "" else 0.0
        except ValueError:
            continue
        panel = {"duplex": row["duplex"].upper(), "method": row["label"], "curve": row["curve"]}.get(panels_by, "")
        key = (panel, row["curve"], row["label"])
        groups.setdefault(key, {}).setdefault(x, []).append(row)
    stats = {}
    for key, by_x in groups.items():
        stats[key] = {}
        for x, rs in by_x.items():
            values = [v for v in (row_value(r, column) for r in rs) if v is not None]
            mean, ci = mean_ci(values)
            stats[key][x] = (mean, ci, len(values), len(rs) - len(values))

    def order(key):
        panel, curve, label = key
        ci = curve_names.index(curve) if curve in curve_names else len(curve_names)
        return (panel, method_rank(label), label, ci)

    keys = sorted(stats, key=order)
    return stats, keys, curve_names, curve_labels


def series_name(curve, label, curve_labels, n_curves, n_labels):
    cl = curve_labels.get(curve, curve)
    if n_curves <= 1 or not cl:
        return label
    if n_labels <= 1:
        return cl
    return f"{label}, {cl}"


def plot_lines(experiment, rows, out_png):
    plot = experiment.get("plot", {})
    column = plot.get("y", "served_percent")
    x_scale = float(plot.get("x_scale", experiment.get("x", {}).get("scale", 1.0)))
    stats, keys, curve_names, curve_labels = summarize(experiment, rows, column)
    panels = sorted({k[0] for k in keys}, key=lambda p: (method_rank(p), p))
    if not panels:
        panels = [""]
    fig, axes = plt.subplots(1, len(panels), figsize=(8.6 if len(panels) == 1 else 6.4 * len(panels), 4.8),
                             squeeze=False)
    labels_all = sorted({k[2] for k in keys}, key=method_rank)
    scenario_key = scenario_keys(experiment)
    bound_values = bound_series(rows, column, plot.get("panels", "none"), scenario_key)
    bounds = {key: {x: mean_ci(v)[0] for x, v in by_x.items()} for key, by_x in bound_values.items()}
    duplex_of = {(r["curve"], r["label"]): r["duplex"].upper() for r in rows}
    hits = limit_hits(rows, plot.get("panels", "none"))
    all_x = [x * x_scale for key in keys for x in stats[key]]
    all_y = [v[0] for key in keys for v in stats[key].values() if v[0] == v[0]]
    # Means closer than 0.6 % of the y range overlap on the page: those are spread along x.
    y_tolerance = 0.006 * ((max(all_y) - min(all_y)) if all_y else 0.0)
    offsets = {}  # per panel: series of different panels never hide each other
    for panel in panels:
        offsets.update(coinciding_offsets(
            [(key, [(x, stats[key][x][0]) for x in sorted(stats[key])]) for key in keys if key[0] == panel],
            (max(all_x) - min(all_x)) if len(set(all_x)) > 1 else 1.0, y_tolerance))
    limit_labelled = shifted = reference_labelled = False
    # plot.reference_x: every series' mean at that x drawn across its panel (fleets: M = 1, one
    # UAV with the whole band), so that what more UAVs add reads off the plot.
    reference_x = plot.get("reference_x")
    reference_label = plot.get("reference_label", f"value at x = {reference_x:g} (dotted)" if reference_x is not None else "")
    for pi, panel in enumerate(panels):
        ax = axes[0][pi]
        pkeys = [k for k in keys if k[0] == panel]
        labels = sorted({k[2] for k in pkeys}, key=method_rank)
        curves_here = [c for c in curve_names if any(k[1] == c for k in pkeys)]
        bound_labelled = False
        for key in pkeys:
            _, curve, label = key
            xs = sorted(stats[key])
            means = [stats[key][x][0] for x in xs]
            cis = [stats[key][x][1] for x in xs]
            ci_index = curve_names.index(curve) if curve in curve_names else 0
            li = labels.index(label) if len(curves_here) > 1 else labels_all.index(label)
            if len(curves_here) > 1 and len(labels) <= len(curves_here):
                # Curves are the main distinction (Figs. 4-9): a colour per curve, a style per scheme.
                color = f"C{ci_index % 10}"
                style = LINESTYLES[li % len(LINESTYLES)]
                marker = MARKERS[li % len(MARKERS)]
            else:
                # Schemes are (Figs. 10, 11, with a solver-variant curve): a colour per scheme, a
                # style per curve.
                li = labels_all.index(label)
                color = f"C{li % 10}"
                style = "-" if len(curves_here) <= 1 else LINESTYLES[curves_here.index(curve) % len(LINESTYLES)]
                marker = MARKERS[li % len(MARKERS)]
            shift = offsets.get(key, {})
            ax.errorbar([x * x_scale + shift.get(x, 0.0) for x in xs], means, yerr=cis, color=color, linestyle=style, marker=marker,
                        markersize=5, capsize=3, linewidth=1.4,
                        label=series_name(curve, label, curve_labels, len(curves_here), len(labels)))
            shifted = shifted or any(shift.values())
            if reference_x is not None and float(reference_x) in stats[key]:
                ax.axhline(stats[key][float(reference_x)][0], color=color, linestyle=":", linewidth=1.0, alpha=0.8,
                           label=None if reference_labelled else reference_label)
                reference_labelled = True
            limited = [(x * x_scale + shift.get(x, 0.0), stats[key][x][0]) for x in xs if hits.get(key, {}).get(x)]
            if limited:
                ax.scatter([p[0] for p in limited], [p[1] for p in limited], s=140, facecolors="none",
                           edgecolors="crimson", linewidths=1.3, zorder=5,
                           label=None if limit_labelled else "a run stopped on a limit")
                limit_labelled = True
            bound_key = (panel, scenario_key.get(curve, curve), duplex_of.get((curve, label), ""))
            if bound_key in bounds:
                by_x = bounds.pop(bound_key)  # once per curve and mode
                bxs = sorted(by_x)
                # Thin, pale and short-dashed with hollow markers of its served curve, so that it
                # never reads as a served curve; one legend entry for all of them.
                ax.plot([x * x_scale for x in bxs], [by_x[x] for x in bxs], color=color, linestyle=(0, (2, 2)),
                        linewidth=0.9, alpha=0.7, marker=marker, markersize=7, markerfacecolor="none",
                        label=None if bound_labelled else "upper bound (thin dashes, hollow markers)")
                bound_labelled = True
        ax.set_xlabel(plot.get("xlabel", experiment.get("x", {}).get("param", "x")))
        ax.set_ylabel(plot.get("ylabel", Y_LABELS.get(column, column)))
        if column == "served_percent":
            ax.set_ylim(-3, 103)
        if "ylim" in plot:
            ax.set_ylim(*plot["ylim"])
        ax.grid(True, alpha=0.3)
        if panel and len(panels) > 1:
            ax.set_title(f"({chr(ord('a') + pi)}) {panel}")
        legend_outside(ax, plot.get("legend"), below=len(panels) > 1)
    n_seeds = len({r["seed"] for r in rows})
    fig.suptitle(f"{textwrap.fill(experiment.get('title', experiment.get('figure', '')), 70)}\n"
                 f"(mean over the seeds of each point, up to {n_seeds}; bars: 95 % CI, Student's t"
                 f"{'; coinciding points side by side' if shifted else ''})", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return stats, keys, curve_labels, column, x_scale, bound_values


def fmt(v):
    if v != v:  # nan
        return "-"
    return f"{v:.1f}" if abs(v) < 1e4 else f"{v:.4g}"


def run_accounting(rows):
    """Markdown lines: how many runs, how many stopped on a limit or failed, by status."""
    by_status = {}
    for r in rows:
        by_status[r.get("status", "")] = by_status.get(r.get("status", ""), 0) + 1
    limit = sum(n for st, n in by_status.items() if st in LIMIT_STATUSES)
    failed = sum(n for st, n in by_status.items() if st in FAILED_STATUSES)
    total = len(rows)
    share = 100.0 * limit / total if total else 0.0
    statuses = ", ".join(f"{st} {n}" for st, n in sorted(by_status.items(), key=lambda kv: -kv[1]))
    return [f"Runs: {total} ({statuses}); stopped on a time or iteration limit: {limit} ({share:.1f} %); "
            f"failed: {failed}."]


def write_summary(experiment, rows, stats, keys, curve_labels, column, x_scale, bounds, csv_path, md_path):
    """bounds: bound_series() of the plot, {(panel, scenario curve, duplex): {x: [bound per seed]}}."""
    bound_stats = {key: {x: (*mean_ci(v), len(v)) for x, v in by_x.items()} for key, by_x in bounds.items()}
    bound_keys = sorted(bound_stats, key=lambda k: (k[0], k[2], list(curve_labels).index(k[1]) if k[1] in curve_labels else 0))
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["panel", "curve", "label", "x", "n", "mean", "ci95", "excluded"])
        for key in keys:
            for x in sorted(stats[key]):
                mean, ci, n, excluded = stats[key][x]
                w.writerow([key[0], key[1], key[2], f"{x:g}", n, f"{mean:.6g}", f"{ci:.6g}", excluded])
        for key in bound_keys:  # the bound of each scenario and mode: label "upper bound <mode>"
            for x in sorted(bound_stats[key]):
                mean, ci, n = bound_stats[key][x]
                w.writerow([key[0], key[1], f"upper bound {key[2]}", f"{x:g}", n, f"{mean:.6g}", f"{ci:.6g}", 0])
    n_curves = len({k[1] for k in keys})
    n_labels = len({k[2] for k in keys})
    xs = sorted({x for key in keys for x in stats[key]})
    lines = [f"### {experiment.get('title', experiment.get('figure'))}", ""]
    if experiment.get("paper"):
        lines += [f"Paper: {experiment['paper']}.", ""]
    if experiment.get("notes"):
        lines += [f"Notes: {experiment['notes']}", ""]
    lines += [f"{Y_LABELS.get(column, column)}: mean ± 95 % CI (n seeds) per point.", ""]
    names = []
    for key in keys:
        name = series_name(key[1], key[2], curve_labels, n_curves, n_labels)
        names.append(f"{key[0]}: {name}" if key[0] and key[0] not in name else name)
    xlabel = experiment.get("plot", {}).get("xlabel", "x")
    lines.append("| " + xlabel + " | " + " | ".join(names) + " |")
    lines.append("|---" * (len(names) + 1) + "|")
    excluded_total = 0
    for x in xs:
        cells = []
        for key in keys:
            if x in stats[key]:
                mean, ci, n, excluded = stats[key][x]
                excluded_total += excluded
                cells.append(f"{fmt(mean)} ± {fmt(ci)} ({n})")
            else:
                cells.append("")
        lines.append(f"| {x * x_scale:g} | " + " | ".join(cells) + " |")
    if excluded_total:
        lines += ["", f"{excluded_total} runs without a certified plan (other than no-feasible-start) are left out."]
    if bound_keys:
        what = "served count" if column in ("served", "served_percent") else "throughput"
        lines += ["", f"Upper bound on the {what} (docs/BOUND.md), in the same units: mean ± 95 % CI (n seeds). "
                  "It depends on the scenario and the mode only, so curves that change only the solver share it.", ""]
        names = []
        for panel, curve, duplex in bound_keys:
            cl = curve_labels.get(curve, curve)
            names.append(f"{duplex}, {cl}" if cl and n_curves > 1 else duplex)
        lines.append("| " + xlabel + " | " + " | ".join(names) + " |")
        lines.append("|---" * (len(names) + 1) + "|")
        for x in xs:
            cells = []
            for key in bound_keys:
                if x in bound_stats[key]:
                    mean, ci, n = bound_stats[key][x]
                    cells.append(f"{fmt(mean)} ± {fmt(ci)} ({n})")
                else:
                    cells.append("")
            lines.append(f"| {x * x_scale:g} | " + " | ".join(cells) + " |")
    lines += [""] + run_accounting(rows)
    text = "\n".join(lines) + "\n"
    with open(md_path, "w") as f:
        f.write(text)
    return text


def plan_label(experiment, row):
    """"FD", or "FD (paper schedule)" for a named curve with a label."""
    cl = curve_label_map(experiment).get(row["curve"], row["curve"])
    return f"{row['label']} ({cl})" if cl else row["label"]


def plot_trajectory(experiment, rows, sweep_dir, out_png, plan_script):
    seeds = sorted({int(r["seed"]) for r in rows})
    if not seeds:
        fail("no runs in results.csv", 1)
    seed = seeds[0]
    chosen = [r for r in rows if int(r["seed"]) == seed and r.get("certified") == "true"]
    chosen.sort(key=lambda r: (method_rank(r["label"]), r["curve"]))
    missing = [r["run_id"] for r in rows if int(r["seed"]) == seed and r.get("certified") != "true"]
    if missing:
        print(f"plot_sweep.py: no certified plan for {', '.join(missing)}; not drawn", file=sys.stderr)
    if not chosen:
        fail(f"no certified plan for seed {seed}", 1)
    scenario = os.path.join(sweep_dir, "runs", chosen[0]["run_id"], "scenario.json")
    plans = [os.path.join(sweep_dir, "runs", r["run_id"], "plan.json") for r in chosen]
    labels = [plan_label(experiment, r) for r in chosen]  # plot_plan.py adds the served count
    if not os.path.exists(plan_script):
        fail(f"{plan_script} not found (the single-plan plotter draws Fig. 3)", 1)
    cmd = [sys.executable, plan_script, scenario, *plans, "-o", out_png, "--labels", ",".join(labels)]
    rc = subprocess.call(cmd)
    if rc != 0:
        fail(f"{' '.join(cmd)} exited with {rc}", 1)
    return chosen, seed


def plot_dir(sweep_dir, args):
    experiment = load_json(args.experiment or os.path.join(sweep_dir, "experiment.json"))
    rows = load_rows(os.path.join(sweep_dir, "results.csv"))
    if not rows:
        fail(f"{sweep_dir}/results.csv has no runs", 1)
    figure = experiment.get("figure", "figure")
    fig_dir = os.path.join(sweep_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    out_png = os.path.join(fig_dir, f"{figure}.png")
    md_path = os.path.join(fig_dir, f"{figure}.md")

    kind = experiment.get("plot", {}).get("kind", "lines")
    if kind == "trajectory":
        chosen, seed = plot_trajectory(experiment, rows, sweep_dir, out_png, args.plan_script)
        lines = [f"### {experiment.get('title', figure)}", ""]
        if experiment.get("paper"):
            lines += [f"Paper: {experiment['paper']}.", ""]
        lines += [f"Seed {seed}:", "", "| plan | served | upper bound | served throughput (Mbit) | status |",
                  "|---|---|---|---|---|"]
        for r in chosen:
            lines.append(f"| {plan_label(experiment, r)} | {r['served']} / {r['K']} | {r.get('upper_bound', '') or '-'} | {float(r['served_throughput_mbit']):.1f} | {r['status']} |")
        text = "\n".join(lines) + "\n"
        with open(md_path, "w") as f:
            f.write(text)
    else:
        stats, keys, curve_labels, column, x_scale, bounds = plot_lines(experiment, rows, out_png)
        text = write_summary(experiment, rows, stats, keys, curve_labels, column, x_scale, bounds,
                             os.path.join(fig_dir, f"{figure}-summary.csv"), md_path)
    print(f"wrote {out_png}")
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        shutil.copy(out_png, os.path.join(args.out, f"{figure}.png"))
        print(f"copied to {os.path.join(args.out, figure + '.png')}")
    return figure, text


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dirs", nargs="+", help="sweep directories (results.csv, experiment.json, runs/)")
    ap.add_argument("--out", help="also copy the PNGs into this directory (e.g. docs/figures)")
    ap.add_argument("--report", help="also write the Markdown summaries of all DIRs to this file")
    ap.add_argument("--experiment", help="experiment file (default DIR/experiment.json; one DIR only)")
    ap.add_argument("--plan-script", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_plan.py"),
                    help="single-plan plotter for trajectory figures (default scripts/plot_plan.py)")
    args = ap.parse_args()
    if args.experiment and len(args.dirs) > 1:
        fail("--experiment works with one DIR only")
    sections = [plot_dir(d, args) for d in args.dirs]
    if args.report:
        parts = []
        if len(sections) > 1:
            parts.append("## Results\n\nMeans over seeds with 95 % confidence intervals "
                         "(Student's t: t(0.975, n - 1) std / sqrt(n)); n = seeds counted per point.\n")
        for figure, text in sections:
            if args.out:  # link the copied PNG under the section's heading
                png = os.path.relpath(os.path.abspath(os.path.join(args.out, figure + ".png")),
                                      os.path.dirname(os.path.abspath(args.report)))
                heading, _, rest = text.partition("\n")
                text = f"{heading}\n\n![{figure}]({png})\n{rest}"
            parts.append(text)
        with open(args.report, "w") as f:
            f.write("\n".join(parts))
        print(f"wrote {args.report}")


if __name__ == "__main__":
    main()
