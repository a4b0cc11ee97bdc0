"""solve() from Python: the CLI's answer, the result record, settings, stopping, the GIL."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import uavrelay
from conftest import PARTIAL_REQUEST, TINY, run_cli

ARRAYS = ("trajectory", "uplink_bandwidth", "downlink_bandwidth", "uplink_power_w", "downlink_power_w")
HISTORY_FIELDS = {"iteration", "phase", "objective", "lambda_sum", "penalty", "mu", "served_rounded",
                  "max_violation", "subproblem_status", "subproblem_iterations", "approximate_s", "solve_s",
                  "evaluate_s", "elapsed_s", "assign_s", "assigned"}


def expect_same_plan_as_cli(scenario_path, tmp_path, duplex, *cli_args, **solve_args):
    """Solves with the CLI and from Python; the served count, the served set and every array agree."""
    out = tmp_path / f"cli-{duplex}.plan.json"
    stdout = run_cli("solve", scenario_path, "--duplex", duplex, "-o", out, "--quiet", *cli_args).stdout
    cli_plan = uavrelay.read_plan(str(out))
    result = uavrelay.solve(uavrelay.read_scenario(str(scenario_path)), duplex, **solve_args)
    assert result.certified
    assert f"status                 {result.status}" in stdout
    assert len(cli_plan.served_ids) == result.served
    assert cli_plan.served_ids == result.plan.served_ids
    # The same code on the same input (in practice equal bit for bit); the tolerance only
    # leaves room for the JSON text round trip of the CLI's plan file.
    for name in ARRAYS:
        np.testing.assert_allclose(getattr(result.plan, name), getattr(cli_plan, name), rtol=1e-9, atol=1e-12,
                                   err_msg=name)
    return result


@pytest.mark.parametrize("duplex", ["fd", "hd"])
def test_tiny_example_same_plan_as_the_cli(tmp_path, duplex):
    result = expect_same_plan_as_cli(TINY, tmp_path, duplex)
    assert result.status == "optimal" and result.served == 3
    assert result.upper_bound == 3 and result.gap == 0


def test_partially_served_scenario_same_plan_as_the_cli(tmp_path):
    request = dict(PARTIAL_REQUEST)
    scenario = uavrelay.generate(request.pop("preset"), seed=request.pop("seed"), **request)
    path = tmp_path / "partial.json"
    scenario.write(str(path))
    result = expect_same_plan_as_cli(path, tmp_path, "fd")
    assert 0 < result.served < scenario.num_devices, result.message


def test_fixed_trajectory_method_same_plan_as_the_cli(tmp_path):
    result = expect_same_plan_as_cli(TINY, tmp_path, "hd", "--method", "fixed-trajectory", method="fixed-trajectory")
    assert result.plan.method == "fixed-trajectory"


def test_result_record(tiny_fd):
    r = tiny_fd
    assert r.status in ("converged", "optimal") and r.certified
    assert r.served == 3 and r.min_served == 3
    assert "certified 3 served" in r.message
    assert r.sca_iterations == len(r.history) >= 1
    assert r.subproblem_iterations == sum(h["subproblem_iterations"] for h in r.history)
    for i, record in enumerate(r.history, start=1):
        assert set(record) == HISTORY_FIELDS
        assert record["iteration"] == i
        assert record["phase"] in ("relax", "penalty", "certify", "throughput")
    assert r.history_csv().splitlines()[0].split(",") == [
        "iteration", "phase", "objective", "lambda_sum", "penalty", "mu", "served_rounded", "max_violation",
        "subproblem_status", "subproblem_iterations", "approximate_s", "solve_s", "evaluate_s", "elapsed_s",
        "assign_s", "assigned"]
    assert r.solve_s > 0


def test_max_throughput_serves_at_least_the_max_served_count(tiny):
    r = uavrelay.solve(tiny, "fd", objective="max-throughput")
    assert r.certified and r.served >= 3
    assert r.plan.objective == "max-throughput"
    assert r.evaluation["total_throughput_mbit"] >= r.start_total_throughput_mbit * (1 - 1e-9)


def test_too_few_served_has_no_plan(tiny):
    r = uavrelay.solve(tiny, "fd", objective="max-throughput", min_served=99)
    assert r.status == "too-few-served" and not r.certified
    assert r.plan is None and r.evaluation is None and r.served == 0


@pytest.mark.parametrize("kwargs, message", [
    (dict(settings={"max_iterations": 0}), r"^settings: max_iterations: must be >= 1, got 0"),
    (dict(settings={"no_such_setting": 1}), r"^no_such_setting: unknown setting"),
    (dict(settings={"warm_start": "maybe"}), r"^warm_start: expected true or false"),
    (dict(settings={"penalty_max": [1]}), r"^penalty_max: expected a number, a string or a bool"),
    (dict(settings=[("max_iterations", 3)]), r"^settings: expected a dict"),
    (dict(objective="max-fun"), r"^objective: must be"),
    (dict(method="magic"), r"^method"),
    (dict(time_limit=-1), r"^settings: time_limit_s: must be >= 0"),
    (dict(time_limit="soon"), r"^time_limit: expected a number"),
    (dict(min_served=-2), r"^min_served: must be a whole number"),
])
def test_bad_requests_name_the_field(tiny, kwargs, message):
    with pytest.raises(uavrelay.InputError, match=message):
        uavrelay.solve(tiny, **kwargs)


def test_settings_reach_the_solver(tiny):
    # max_iterations 1 stops the main loop after one SCA iteration, and bools go in as bools.
    r = uavrelay.solve(tiny, "fd", settings={"max_iterations": 1, "relaxation_iterations": 1, "warm_start": True})
    assert r.status in ("iteration-limit", "converged", "optimal"), r.message
    assert sum(1 for h in r.history if h["phase"] in ("relax", "penalty")) == 1
    assert r.plan.provenance["settings"]["warm_start"] is True


def test_progress_sees_every_iteration_and_true_stops_the_solve():
    request = dict(PARTIAL_REQUEST)
    scenario = uavrelay.generate(request.pop("preset"), seed=request.pop("seed"), **request)
    seen = []

    def progress(record):
        seen.append(record["iteration"])
        return record["iteration"] >= 2  # stop after the second SCA iteration

    r = uavrelay.solve(scenario, "fd", progress=progress)
    assert seen == [1, 2]
    assert r.status == "interrupted" and "stop requested" in r.message
    assert len(r.history) == 2
    assert r.certified and uavrelay.evaluate(scenario, r.plan)["valid"]


def test_an_exception_in_progress_stops_the_solve_and_propagates(tiny):
    calls = []

    def progress(record):
        calls.append(record)
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        uavrelay.solve(tiny, "fd", progress=progress)
    assert len(calls) == 1
    assert uavrelay.solve(tiny, "fd").served == 3  # the module is still usable


def test_the_gil_is_released_while_solving():
    # A second thread ticks every millisecond; it can only tick inside a solve call if the call
    # does not hold the GIL. A call holding it would let through at most a tick or two at its
    # edges (Python hands the GIL over every 5 ms), so the count is taken only inside the calls,
    # which are repeated until 0.3 s of solving has passed, however fast the machine.
    scenario = uavrelay.generate("paper-default", seed=1, K=20)  # about 0.1 s a solve
    ticks = []
    done = threading.Event()

    def ticker():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    calls = []
    try:
        time.sleep(0.02)
        while sum(end - start for start, end in calls) < 0.3:
            start = time.monotonic()
            uavrelay.solve(scenario, "fd")
            calls.append((start, time.monotonic()))
    finally:
        done.set()
        thread.join()
    inside = sum(1 for t in ticks if any(start < t < end for start, end in calls))
    solving = sum(end - start for start, end in calls)
    # A free GIL gives about one tick a millisecond (300 here); a held one about 2 a call. The
    # bound of 10 a call and 30 in all leaves a loaded machine a factor of 5 to 10.
    assert inside >= max(30, 10 * len(calls)), f"{inside} ticks in {solving:.3f} s of {len(calls)} solves"


def test_solves_from_two_threads_give_the_sequential_answer(tiny, tiny_fd):
    results = [None, None]

    def run(i):
        results[i] = uavrelay.solve(tiny, "fd")

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert r.served == tiny_fd.served
        np.testing.assert_array_equal(r.plan.trajectory, tiny_fd.plan.trajectory)


# The child solves with a builtin callable as progress (list.append runs no Python bytecode,
# so only the module's own signal check can notice Ctrl-C); a watcher thread (free to run: the
# GIL is released) tells the parent when the first iteration is done.
CTRL_C_CHILD = textwrap.dedent("""
    import sys, threading, time, uavrelay
    request = dict({request!r})
    scenario = uavrelay.generate(request.pop("preset"), seed=request.pop("seed"), **request)
    seen = []
    def watch():
        while not seen:
            time.sleep(0.001)
        print("iteration 1", flush=True)
    threading.Thread(target=watch, daemon=True).start()
    try:
        uavrelay.solve(scenario, "fd", progress=seen.append)
        print("finished", len(seen), flush=True)
    except KeyboardInterrupt:
        print("interrupted", len(seen), flush=True)
        # Cleanly stopped: the next solve works.
        print("after", uavrelay.solve(uavrelay.read_scenario(sys.argv[1]), "fd").served, flush=True)
""")


def test_ctrl_c_interrupts_a_solve_cleanly():
    # The partial scenario takes 9 SCA iterations or more; SIGINT after the first one must end
    # the solve by the end of the iteration that is running (its progress call).
    child = subprocess.Popen([sys.executable, "-c", CTRL_C_CHILD.format(request=PARTIAL_REQUEST), str(TINY)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        first = child.stdout.readline()
        assert first.startswith("iteration 1"), first + child.stderr.read()
        child.send_signal(signal.SIGINT)
        rest, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
    lines = rest.splitlines()
    assert child.returncode == 0, err
    assert lines and lines[0].startswith("interrupted"), rest + err
    # Iterations seen: 1 when the parent signalled, then those that ran before the signal
    # arrived, then the one in flight; uninterrupted there would be 9 or more.
    assert int(lines[0].split()[1]) <= 5, rest
    assert lines[-1] == "after 3"


def test_max_throughput_from_a_start_plan(tiny, tiny_fd):
    r = uavrelay.solve(tiny, "fd", objective="max-throughput", start=tiny_fd.plan)
    assert r.certified and r.served >= tiny_fd.served
    # The same evaluator on the same plan: equal up to rounding.
    assert r.start_total_throughput_mbit == pytest.approx(tiny_fd.evaluation["total_throughput_mbit"], rel=1e-9)
    bad = tiny_fd.plan.copy()
    bad.downlink_bandwidth = np.zeros((3, 30))  # claims 3 served, delivers nothing
    with pytest.raises(uavrelay.InputError, match="^start: the start plan does not pass the evaluator"):
        uavrelay.solve(tiny, "fd", objective="max-throughput", start=bad)
