"""scripts/plot_sweep.py on a results.csv with a garbage row: the row is named, exit 2, no
traceback (issue 21: it used to end in a Python traceback, which `uavrelay plot` reported as
exit 3). The rows are hand-made; no solver runs."""
import csv
import json
import os
import subprocess
import sys

import pytest

SCRIPTS = os.path.join(os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                       "scripts")

COLUMNS = ["figure", "run_id", "x_param", "x", "curve", "label", "method", "duplex", "objective", "seed", "K",
           "certified", "served", "served_percent", "served_throughput_mbit", "total_throughput_mbit",
           "min_served", "upper_bound", "throughput_upper_bound_mbit", "status", "sca_iterations",
           "ipopt_iterations", "solve_s", "wall_s"]

EXPERIMENT = {"format": "uavrelay-experiment/1", "figure": "t", "title": "t", "preset": "paper-default",
              "x": {"param": "cache_mbit", "values": [100]}, "curves": [{"name": "a", "label": "A"}],
              "methods": ["sca"], "duplex": ["fd"], "seeds": 2,
              "plot": {"y": "served_percent", "xlabel": "C", "ylabel": "served (%)"}}


def good_row(seed):
    return {"figure": "t", "run_id": f"x=100_curve=a_method=sca_duplex=fd_seed={seed}", "x_param": "cache_mbit",
            "x": "100", "curve": "a", "label": "FD", "method": "sca", "duplex": "fd", "objective": "max-served",
            "seed": str(seed), "K": "10", "certified": "true", "served": "5", "served_percent": "50.0",
            "served_throughput_mbit": "10.5", "total_throughput_mbit": "10.5", "min_served": "5",
            "upper_bound": "8", "throughput_upper_bound_mbit": "", "status": "converged", "sca_iterations": "3",
            "ipopt_iterations": "40", "solve_s": "0.5", "wall_s": "0.6"}


def plot(tmp_path, lines):
    """Writes the sweep folder (experiment.json, results.csv from `lines`) and runs the script."""
    (tmp_path / "experiment.json").write_text(json.dumps(EXPERIMENT))
    with open(tmp_path / "results.csv", "w", newline="") as f:
        f.write(",".join(COLUMNS) + "\n")
        for line in lines:
            f.write(line + "\n")
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_sweep.py"), str(tmp_path)],
                          capture_output=True, text=True, timeout=120, env=env)


def csv_line(row):
    return ",".join(row[c] for c in COLUMNS)


def test_good_rows_plot(tmp_path):
    done = plot(tmp_path, [csv_line(good_row(1)), csv_line(good_row(2))])
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "figures" / "t.png").exists()


@pytest.mark.parametrize("bad, message", [
    (lambda: "garbage,row,with,junk", "line 3 (run 'row'): fewer fields than the header has"),
    (lambda: csv_line(dict(good_row(2), served_percent="lots")), "line 3 (run 'x=100_curve=a_method=sca_duplex=fd_seed=2'): served_percent 'lots' is not a number"),
    (lambda: csv_line(dict(good_row(2), seed="two")), "seed 'two' is not a whole number"),
    (lambda: csv_line(dict(good_row(2), K="nan")), "K 'nan' is not a finite number"),
    (lambda: csv_line(dict(good_row(2), certified="maybe")), "certified 'maybe' is not true or false"),
    (lambda: csv_line(good_row(2)) + ",extra", "more fields than the header has"),
])
def test_a_garbage_row_is_named_and_exits_2(tmp_path, bad, message):
    done = plot(tmp_path, [csv_line(good_row(1)), bad()])
    assert done.returncode == 2, done.stdout + done.stderr
    assert "Traceback" not in done.stderr
    assert message in done.stderr, done.stderr
    assert "results.csv: line 3" in done.stderr
