"""Ctrl-C and the time limit inside one long subproblem (Python and the CLI): neither waits for
the end of the SCA iteration that is running."""

import os
import re
import signal
import subprocess
import sys
import textwrap
import time

import uavrelay
from conftest import cli_path

# Fig. 10's shape at K 300: cheap to build (well under a second), slow to solve; its first
# subproblem alone takes over 5 s (hundreds of Newton steps of ~0.05-0.1 s each).
K300_REQUEST = dict(preset="fig10", seed=1, K=300)


def default_sigint():
    # A child started from a job that ignores SIGINT would inherit SIG_IGN (and Python would
    # then install no KeyboardInterrupt handler).
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_after(command, delay_s, ready_line=None, timeout_s=60):
    """Starts `command`, sends SIGINT `delay_s` after it printed `ready_line` (or started);
    returns (returncode, stdout, stderr, seconds from the signal to the end)."""
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             preexec_fn=default_sigint, env=os.environ.copy())
    try:
        if ready_line is not None:
            first = child.stdout.readline()
            assert first.startswith(ready_line), first + child.stderr.read()
        time.sleep(delay_s)
        assert child.poll() is None, "finished before the signal: " + child.stdout.read() + child.stderr.read()
        signalled = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=timeout_s)
        return child.returncode, out, err, time.monotonic() - signalled
    finally:
        if child.poll() is None:
            child.kill()


PYTHON_CHILD = textwrap.dedent("""
    import time, uavrelay
    request = dict({request!r})
    scenario = uavrelay.generate(request.pop("preset"), seed=request.pop("seed"), **request)
    print("solving", flush=True)
    started = time.monotonic()
    try:
        r = uavrelay.solve(scenario, "fd")
        print("finished", r.status, flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        # Cleanly stopped: the next solve works.
        print("after", uavrelay.solve(uavrelay.generate("paper-default", seed=1, K=3), "fd").certified,
              flush=True)
""")


def test_ctrl_c_stops_a_python_solve_inside_its_first_subproblem():
    # Before the stop flag reached the interior-point method, KeyboardInterrupt came only after
    # the first subproblem (over 5 s here, minutes at K 5,000).
    rc, out, err, seconds = interrupt_after([sys.executable, "-c", PYTHON_CHILD.format(request=K300_REQUEST)], 1.0,
                                            ready_line="solving")
    assert rc == 0, err
    lines = out.splitlines()
    assert lines and lines[0] == "interrupted", out + err
    assert lines[-1] == "after True", out + err
    # A Newton step is ~0.1 s here; then the best point so far is certified. 4 s leaves room
    # for a loaded machine.
    assert seconds < 4, f"{seconds:.1f} s from SIGINT to KeyboardInterrupt"


def test_ctrl_c_ends_a_cli_solve_with_its_best_plan(tmp_path):
    scenario = tmp_path / "k300.json"
    plan = tmp_path / "k300.plan.json"
    request = dict(K300_REQUEST)
    subprocess.run([cli_path(), "generate", "--preset", request.pop("preset"), "--seed", str(request.pop("seed")),
                    "--set", f"K={request.pop('K')}", "-o", str(scenario)], check=True, capture_output=True)
    rc, out, err, seconds = interrupt_after([cli_path(), "solve", str(scenario), "-q", "-o", str(plan)], 1.5)
    assert rc == 130, out + err
    assert seconds < 4, f"{seconds:.1f} s from SIGINT to the end"
    assert "status                 interrupted" in out, out + err
    assert "interrupted (Ctrl-C)" in err
    # The plan written is certified: the evaluator passes it, and it serves at least the floor.
    evaluation = uavrelay.evaluate(uavrelay.read_scenario(str(scenario)), uavrelay.read_plan(str(plan)))
    assert evaluation["valid"]
    assert evaluation["served"] > 0


def test_time_limit_holds_inside_the_first_subproblem(tmp_path):
    # K 2,000: built in a second, but the analysis of its first subproblem's KKT matrix (dim
    # ~800k) alone took longer than the subproblem's share of a 2 s limit, and the solve ran
    # 4.5 s. The limit holds within 10 % plus a second on the solve's own clock (what the limit
    # governs); the whole process may take 2 s more to start, read the scenario and write the
    # plan on a loaded machine.
    scenario = tmp_path / "k2000.json"
    subprocess.run([cli_path(), "generate", "--preset", "fig10", "--seed", "1", "--set", "K=2000", "-o",
                    str(scenario)], check=True, capture_output=True)
    limit = 2.0
    started = time.monotonic()
    completed = subprocess.run([cli_path(), "solve", str(scenario), "-q", "--time-limit", str(limit), "-o",
                                str(tmp_path / "k2000.plan.json")], capture_output=True, text=True, timeout=120)
    seconds = time.monotonic() - started
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "status                 time-limit" in completed.stdout, completed.stdout
    solve_s = float(re.search(r"^time +([0-9.]+) s$", completed.stdout, re.M).group(1))
    assert solve_s <= 1.1 * limit + 1, f"solve {solve_s:.1f} s with --time-limit {limit}"
    assert seconds <= 1.1 * limit + 3, f"{seconds:.1f} s for the whole process with --time-limit {limit}"


def test_a_subproblem_stopped_short_of_its_deadline_ends_the_solve_on_time(tmp_path):
    # The interior-point method stops before a Newton step it predicts would overrun the
    # deadline (at K 2,000 one factorization takes seconds), so the budget itself has not
    # expired yet when the phase ends: that was reported as subproblem-failed.
    scenario = tmp_path / "k2000.json"
    subprocess.run([cli_path(), "generate", "--preset", "fig10", "--seed", "1", "--set", "K=2000", "-o",
                    str(scenario)], check=True, capture_output=True)
    completed = subprocess.run([cli_path(), "solve", str(scenario), "-q", "--time-limit", "30", "-o",
                                str(tmp_path / "k2000.plan.json")], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "ipm:Time_Limit" in completed.stdout, completed.stdout
    assert "status                 time-limit" in completed.stdout, completed.stdout


FLEET_CHILD = textwrap.dedent("""
    import uavrelay
    fleet = uavrelay.generate_fleet("fleet", seed=1, K=400, M=2)
    print("solving", flush=True)
    try:
        r = uavrelay.solve_fleet(fleet, "fd")
        print("finished", r.status, flush=True)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        small = uavrelay.generate_fleet("fleet", seed=1, K=4, M=2)
        print("after", uavrelay.solve_fleet(small, "fd").certified, flush=True)
""")


def test_ctrl_c_stops_a_python_fleet_solve_inside_a_subproblem():
    # 200 devices a UAV: each UAV's first subproblem takes several seconds. solve_fleet used to
    # hold the GIL and look at signals only between SCA iterations.
    rc, out, err, seconds = interrupt_after([sys.executable, "-c", FLEET_CHILD], 1.5, ready_line="solving")
    assert rc == 0, err
    lines = out.splitlines()
    assert lines and lines[0] == "interrupted", out + err
    assert lines[-1] == "after True", out + err
    assert seconds < 4, f"{seconds:.1f} s from SIGINT to KeyboardInterrupt"
