"""The figure tables of scripts/plot_sweep.py and scripts/paper_claims.py on hand-made rows.

No solver runs here: the rows are written out so that every mean, bound and count below is
worked out by hand.
"""
import csv
import os
import subprocess
import sys

import pytest

SCRIPTS = os.path.join(os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                       "scripts")
sys.path.insert(0, SCRIPTS)
import plot_sweep  # noqa: E402

COLUMNS = ["figure", "run_id", "x_param", "x", "curve", "label", "method", "duplex", "objective", "seed", "K",
           "certified", "served", "served_percent", "served_throughput_mbit", "total_throughput_mbit",
           "min_served", "upper_bound", "throughput_upper_bound_mbit", "status", "sca_iterations",
           "subproblem_iterations", "solve_s", "wall_s"]


def row(x, curve, label, seed, served, bound, status="converged", thr="", thr_bound="", certified=True):
    duplex = "hd" if label.startswith(("HD", "BHD")) else "fd"
    return {"figure": "t", "run_id": f"{x}-{curve}-{label}-{seed}", "x_param": "cache_mbit", "x": str(x),
            "curve": curve, "label": label, "method": "sca", "duplex": duplex, "objective": "max-served",
            "seed": str(seed), "K": "10", "certified": "true" if certified else "false",
            "served": str(served) if certified else "", "served_percent": "",
            "served_throughput_mbit": str(thr), "total_throughput_mbit": str(thr), "min_served": "0",
            "upper_bound": str(bound), "throughput_upper_bound_mbit": str(thr_bound), "status": status,
            "sca_iterations": "1", "subproblem_iterations": "1", "solve_s": "0.1", "wall_s": "0.1"}


EXPERIMENT = {"figure": "t", "title": "t", "curves": [
    {"name": "a", "label": "A", "set": {"K": 10}},
    {"name": "a-paper", "label": "A, paper schedule", "set": {"K": 10}, "solver_set": {"relaxation_iterations": 0}},
    {"name": "b", "label": "B", "set": {"K": 12}}]}


def test_curves_that_change_only_the_solver_share_the_bound_of_their_scenario():
    keys = plot_sweep.scenario_keys(EXPERIMENT)
    assert keys == {"a": "a", "a-paper": "a", "b": "b"}


def test_bound_series_has_one_value_per_seed_in_the_plotted_units():
    rows = [row(100, "a", "FD", 1, 5, 8), row(100, "a", "BFD1", 1, 4, 8),   # same seed: one bound
            row(100, "a-paper", "FD", 1, 3, 8), row(100, "a", "FD", 2, 6, 6)]
    series = plot_sweep.bound_series(rows, "served_percent", "none", plot_sweep.scenario_keys(EXPERIMENT))
    assert list(series) == [("", "a", "FD")]
    assert sorted(series[("", "a", "FD")][100.0]) == [60.0, 80.0]  # K 10: 6 and 8 devices
    served = plot_sweep.bound_series(rows, "served", "none", plot_sweep.scenario_keys(EXPERIMENT))
    assert sorted(served[("", "a", "FD")][100.0]) == [6.0, 8.0]


def test_throughput_figures_use_the_throughput_bound():
    rows = [row(500, "a", "FD", 1, 5, 8, thr=400.0, thr_bound=900.5), row(500, "a", "HD", 1, 5, 8, thr=300.0, thr_bound=700.0)]
    series = plot_sweep.bound_series(rows, "served_throughput_mbit", "none", plot_sweep.scenario_keys(EXPERIMENT))
    assert series[("", "a", "FD")][500.0] == [900.5]
    assert series[("", "a", "HD")][500.0] == [700.0]
    # A max-served row has no throughput bound: nothing to draw.
    assert plot_sweep.bound_value(row(500, "a", "FD", 1, 5, 8), "total_throughput_mbit") is None


def test_run_accounting_counts_limits_and_failures():
    rows = [row(1, "a", "FD", s, 1, 2) for s in range(1, 8)]
    rows += [row(1, "a", "FD", 8, 1, 2, status="time-limit"), row(1, "a", "FD", 9, 1, 2, status="iteration-limit"),
             row(1, "a", "FD", 10, 0, 2, status="crashed", certified=False)]
    (line,) = plot_sweep.run_accounting(rows)
    assert "Runs: 10 (" in line
    assert "stopped on a time or iteration limit: 2 (20.0 %)" in line
    assert "failed: 1." in line


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)


def test_paper_claims_reports_the_mean_and_ci_of_each_point(tmp_path):
    # Fig. 7's first claim: FD at C 400, S_k [10, 30]. Served 8, 9, 10 of 10: mean 90 %, sample
    # std 10 %, CI t(0.975, 2) * 10 / sqrt(3) = 4.303 * 5.774 = 24.8 %.
    rows = [row(400, "S10-30", "FD", s, 7 + s, 10) for s in (1, 2, 3)]
    rows += [row(400, "S10-30", "HD", 1, 4, 10), row(100, "S10-30", "FD", 1, 1, 10)]
    write_csv(tmp_path / "fig7.csv", rows)
    out = subprocess.run([sys.executable, os.path.join(SCRIPTS, "paper_claims.py"), "--results", str(tmp_path)],
                         check=True, capture_output=True, text=True).stdout
    assert "| FD % at C 400, S_k 10-30 | 85 | 90.0 ± 24.8 % (n 3) |" in out
    assert "| HD % at C 400, S_k 10-30 | 40 | 40.0 ± 0.0 % (n 1) |" in out
    assert "| upper bound FD % at C 400, S_k 10-30 |  | 100 ± 0 (n 3) |" in out
    assert "fig4.csv not found" in out


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
