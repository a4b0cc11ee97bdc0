"""Hostile but legal Python never crashes, aborts or hangs the interpreter (issue 21): objects made
by __new__, pickle protocols 0 and 1, a progress callback that solves, a fork while another thread
solves, non-finite plan values, Ipopt options that would abort. Each case that used to kill or
hang the interpreter runs in a child interpreter with a timeout, so a regression fails the test
instead of taking pytest down with it."""

import os
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import uavrelay
from conftest import TINY

CLASSES = ("Scenario", "Plan", "SolveResult", "Devices", "FleetScenario", "FleetPlan", "FleetSolveResult")


def run_python(code, timeout=120):
    """Runs `code` in a fresh interpreter (this one's sys.path); returns the CompletedProcess."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    prelude = f"import pickle, sys, threading, uavrelay\nTINY = {str(TINY)!r}\n"
    try:
        return subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code)], capture_output=True,
                              text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired as error:
        pytest.fail(f"the interpreter hung (killed after {timeout} s): {error.stdout!r} {error.stderr!r}")


def expect_ok(completed, *expected_lines):
    assert completed.returncode == 0, f"exit {completed.returncode}:\n{completed.stdout}\n{completed.stderr}"
    lines = completed.stdout.splitlines()
    for line in expected_lines:
        assert line in lines, completed.stdout + completed.stderr


@pytest.mark.parametrize("name", CLASSES)
def test_no_object_without_its_cpp_value(name):
    # __new__ used to hand out an object whose C++ value was never constructed: garbage
    # lengths, 128 TiB allocations, segfaults on the first attribute.
    completed = run_python(f"""
        cls = uavrelay.{name}
        base = cls.__mro__[1]
        class Sub(cls):
            pass
        for make in (lambda: cls.__new__(cls), lambda: cls(), lambda: object.__new__(cls),
                     lambda: base.__new__(cls), lambda: Sub(), lambda: base.__new__(base)):
            try:
                made = make()
            except TypeError as error:
                print("TypeError", "made by uavrelay's functions" in str(error) or "not safe" in str(error)
                      or "no C++ type" in str(error))
            else:
                print("made", type(made).__name__)
    """)
    expect_ok(completed)
    assert completed.stdout.splitlines() == ["TypeError True"] * 6, completed.stdout + completed.stderr


def test_scenarios_and_plans_pickle_at_every_protocol():
    # Protocols 0 and 1 used to abort the interpreter (copyreg made a bare pybind11 base object).
    completed = run_python("""
        scenario = uavrelay.read_scenario(TINY)
        plan = uavrelay.equal_share_plan(scenario, "hd")
        for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
            s = pickle.loads(pickle.dumps(scenario, protocol=protocol))
            p = pickle.loads(pickle.dumps(plan, protocol=protocol))
            print(protocol, s.to_json() == scenario.to_json(), p.to_json() == plan.to_json())
    """)
    expect_ok(completed, *[f"{p} True True" for p in range(pickle.HIGHEST_PROTOCOL + 1)])


def test_results_and_device_tables_refuse_pickling_with_a_type_error():
    completed = run_python("""
        scenario = uavrelay.read_scenario(TINY)
        result = uavrelay.solve(scenario, settings={"compute_bound": False})
        for value in (result, scenario.devices):
            for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
                try:
                    pickle.dumps(value, protocol=protocol)
                    print("pickled", type(value).__name__, protocol)
                except TypeError as error:
                    print("TypeError", "cannot pickle uavrelay." in str(error))
    """)
    expect_ok(completed)
    assert completed.stdout.splitlines() == ["TypeError True"] * (2 * (pickle.HIGHEST_PROTOCOL + 1)), completed.stdout


def test_a_progress_callback_that_solves_raises_instead_of_waiting_forever():
    # It used to deadlock on the solve lock its own solve held (Ctrl-C and limits had no effect).
    completed = run_python("""
        scenario = uavrelay.read_scenario(TINY)
        try:
            uavrelay.solve(scenario, progress=lambda record: uavrelay.solve(scenario))
            print("no error")
        except RuntimeError as error:
            print("RuntimeError", "progress callback" in str(error))
        print(uavrelay.solve(scenario).served)  # the lock is free again
    """, timeout=90)
    expect_ok(completed, "RuntimeError True", "3")


def test_a_child_forked_while_another_thread_solves_can_solve():
    # A fork (multiprocessing's default start method) while another thread held the solve lock
    # left the child waiting forever on the inherited lock. The solving thread is held inside
    # its first progress callback, so the lock is certainly held when the child is forked.
    completed = run_python("""
        import multiprocessing, warnings
        warnings.simplefilter("ignore", DeprecationWarning)  # fork with threads (Python 3.12)
        scenario = uavrelay.read_scenario(TINY)
        solving, release = threading.Event(), threading.Event()
        def hold(record):
            solving.set()
            release.wait(120)
        thread = threading.Thread(target=lambda: print("thread", uavrelay.solve(scenario, progress=hold).served))
        thread.start()
        assert solving.wait(60)
        def child(queue):
            queue.put(uavrelay.solve(uavrelay.read_scenario(TINY)).served)
        context = multiprocessing.get_context("fork")
        queue = context.Queue()
        process = context.Process(target=child, args=(queue,))
        process.start()
        process.join(60)
        alive = process.is_alive()
        if alive:
            process.kill()
            process.join()
        print("child", "hung" if alive else process.exitcode, queue.get(timeout=5) if not alive else "")
        release.set()
        thread.join()
    """, timeout=150)
    expect_ok(completed, "child 0 3", "thread 3")


def test_ctrl_c_interrupts_a_solve_that_waits_for_another_threads_solve():
    # The wait for the solve lock used to hold no GIL and check no signal: Ctrl-C was ignored
    # for as long as the other thread's solve ran.
    completed = run_python("""
        import os, signal, time
        scenario = uavrelay.read_scenario(TINY)
        solving, release = threading.Event(), threading.Event()
        def hold(record):
            solving.set()
            release.wait(120)
        thread = threading.Thread(target=lambda: print("thread", uavrelay.solve(scenario, progress=hold).served))
        thread.start()
        assert solving.wait(60)
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        started = time.monotonic()
        try:
            uavrelay.solve(scenario)
            print("not interrupted")
        except KeyboardInterrupt:
            print("interrupted within 5 s", time.monotonic() - started < 5)
        release.set()
        thread.join()
    """, timeout=90)
    expect_ok(completed, "interrupted within 5 s True", "thread 3")


def test_non_finite_plan_values_are_refused_naming_the_entry(tiny):
    # They used to be accepted and written as null: the file could not be read back.
    plan = uavrelay.equal_share_plan(tiny, "fd")
    before = plan.to_json()
    for name in ("uplink_bandwidth", "downlink_bandwidth", "uplink_power_w", "downlink_power_w"):
        for bad in (np.nan, np.inf, -np.inf):
            values = getattr(plan, name)
            values[1, 2] = bad
            with pytest.raises(uavrelay.InputError) as error:
                setattr(plan, name, values)
            assert error.value.problems[0][0] == f"{name}[1][2]"
            assert "finite" in error.value.problems[0][1]
    trajectory = plan.trajectory
    trajectory[4, 1] = np.nan
    with pytest.raises(uavrelay.InputError) as error:
        plan.trajectory = trajectory
    assert error.value.problems[0][0] == "trajectory[4][1]"
    assert plan.to_json() == before  # a refused value changes nothing
    assert uavrelay.Plan.from_json(plan.to_json()).to_json() == before


def test_ipopt_options_that_would_abort_the_interpreter_are_input_errors():
    # linear_solver=ma97 (not built in) used to pass the checks, then Ipopt aborted the process.
    completed = run_python("""
        scenario = uavrelay.read_scenario(TINY)
        for options in ("linear_solver=ma97", "output_file=" + TINY, "max_iter=4294967297"):
            try:
                uavrelay.solve(scenario, settings={"backend": "ipopt", "ipopt_options": options})
                print("solved")
            except uavrelay.InputError as error:
                print("InputError", error.problems[0][1].split(":")[0])
    """)
    expect_ok(completed, "InputError ipopt_options.linear_solver", "InputError ipopt_options.output_file",
              "InputError ipopt_options.max_iter")
    assert open(TINY).read().startswith("{")  # output_file never touched the scenario


def test_fleet_objects_refuse_pickling_with_a_type_error():
    # Like Scenario before it was guarded, a fleet object at protocol 0 or 1 would reach
    # copyreg's bare pybind11 base object and abort the interpreter.
    completed = run_python("""
        fleet = uavrelay.generate_fleet("fleet", 1, K=4, M=2)
        plan = uavrelay.empty_fleet_plan(fleet, "fd")
        for value in (fleet, plan):
            for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
                try:
                    pickle.dumps(value, protocol=protocol)
                    print("pickled", type(value).__name__, protocol)
                except TypeError as error:
                    print("TypeError", "cannot pickle uavrelay.Fleet" in str(error))
    """)
    expect_ok(completed)
    assert completed.stdout.splitlines() == ["TypeError True"] * (2 * (pickle.HIGHEST_PROTOCOL + 1)), completed.stdout
