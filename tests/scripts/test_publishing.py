"""The scripts between sweeps and the docs: restore_sweep.py and embed_tables.py.

restore_sweep.py: a real (tiny) sweep runs once with 1 seed; its table is restored into a new
directory, and the sweep with 2 seeds then runs only the 4 runs of seed 2 and keeps the
restored rows as they were. embed_tables.py: the generated span of RESULTS.md, on hand-made
tables.
"""
import csv
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPTS = os.path.join(SOURCE, "scripts")
sys.path.insert(0, SCRIPTS)
import restore_sweep  # noqa: E402

EXPERIMENT = os.path.join(SOURCE, "tests", "fixtures", "tiny-experiment.json")
CLI = os.environ.get("UAVRELAY_CLI")


def sweep(out_dir, seeds, *extra):
    return subprocess.run([CLI, "sweep", EXPERIMENT, "-o", str(out_dir), "--seeds", str(seeds), "--jobs", "1",
                           *extra], capture_output=True, text=True, timeout=600)


def rows(path):
    with open(path, newline="") as f:
        return {r["run_id"]: r for r in csv.DictReader(f)}


@pytest.mark.skipif(not CLI, reason="needs UAVRELAY_CLI (set by CTest)")
def test_a_restored_sweep_runs_only_the_missing_seeds(tmp_path):
    first = sweep(tmp_path / "first", 1)
    assert first.returncode == 0, first.stderr
    table = tmp_path / "first" / "results.csv"
    committed = rows(table)
    assert len(committed) == 4  # 2 cache sizes x FD/HD, seed 1

    assert restore_sweep.main([str(table), str(tmp_path / "restored")]) == 0
    again = sweep(tmp_path / "restored", 2)
    assert again.returncode == 0, again.stderr
    assert "4 already done, 4 to do" in again.stderr
    resumed = rows(tmp_path / "restored" / "results.csv")
    assert len(resumed) == 8
    for run_id, row in committed.items():
        assert resumed[run_id] == row  # the restored rows come back unchanged
    assert {r["seed"] for r in resumed.values()} == {"1", "2"}
    # Restored runs have no plan (the table has none); the new ones do.
    for run_id, row in resumed.items():
        has_plan = (tmp_path / "restored" / "runs" / run_id / "plan.json").exists()
        assert has_plan == (row["seed"] == "2"), run_id


def test_restore_refuses_a_directory_with_runs_and_unsafe_ids(tmp_path):
    table = tmp_path / "t.csv"
    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run_id", "seed"])
        w.writerow(["a", "1"])
    assert restore_sweep.main([str(table), str(tmp_path / "d")]) == 0
    assert (tmp_path / "d" / "runs" / "a" / "result.json").exists()
    assert restore_sweep.main([str(table), str(tmp_path / "d")]) == 1  # already holds runs

    with open(table, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run_id", "seed"])
        w.writerow(["../escape", "1"])
    assert restore_sweep.main([str(table), str(tmp_path / "e")]) == 1
    assert not (tmp_path / "escape").exists()

    with open(table, "w", newline="") as f:
        f.write("seed\n1\n")
    assert restore_sweep.main([str(table), str(tmp_path / "f")]) == 1  # no run_id column


def test_embed_tables_replaces_only_the_generated_span(tmp_path):
    import embed_tables
    results = tmp_path / "results"
    results.mkdir()
    for n in range(3, 12):
        (results / f"fig{n}.md").write_text(f"### Fig. {n}: title {n}\n\n| x | y |\n|---|---|\n| 1 | {n} |\n")
    doc = tmp_path / "RESULTS.md"
    doc.write_text("# R\n\nprose\n\n### Table: Fig. 3: old\n\nstale\n\n## Raw results\n\nrows\n")
    assert embed_tables.main([str(doc), str(results)]) == 0
    text = doc.read_text()
    assert text.startswith("# R\n\nprose\n\n### Table: Fig. 3: title 3\n")
    assert "stale" not in text and text.endswith("## Raw results\n\nrows\n")
    assert text.count("### Table: Fig.") == 9 and "| 1 | 11 |" in text
    (results / "fig7.md").write_text("no heading\n")
    assert embed_tables.main([str(doc), str(results)]) == 1
    assert "| 1 | 11 |" in doc.read_text()  # a failed refresh leaves the file as it was
