"""Plans: arrays (shapes, dtypes), JSON round trips, setters; evaluate and simulate give the
CLI's --json dicts (the library's own report code), with numpy arrays for simulate."""

import json
import pickle

import numpy as np
import pytest

import uavrelay
from conftest import FIXTURES, TINY, run_cli

ARRAYS = ("uplink_bandwidth", "downlink_bandwidth", "uplink_power_w", "downlink_power_w")


def test_plan_arrays_have_the_documented_shapes(tiny_fd):
    plan = tiny_fd.plan
    assert plan.num_devices == 3 and plan.num_slots == 30
    assert plan.trajectory.shape == (30, 2) and plan.trajectory.dtype == np.float64
    for name in ARRAYS:
        array = getattr(plan, name)
        assert array.shape == (3, 30), name
        assert array.dtype == np.float64, name
    assert plan.device_ids == ["d1", "d2", "d3"]
    assert plan.served_ids == ["d1", "d2", "d3"]
    assert plan.duplex == "fd" and plan.objective == "max-served" and plan.method == "sca"
    assert plan.scenario == "example-tiny"
    # 3 of 3 served meets the upper bound: the solve stops there (docs/BOUND.md).
    assert plan.provenance["status"] == "optimal"


def test_plan_json_round_trips(tiny_fd, tmp_path):
    plan = tiny_fd.plan
    text = plan.to_json()
    assert uavrelay.Plan.from_json(text).to_json() == text
    path = tmp_path / "tiny.plan.json"
    plan.write(str(path))
    assert path.read_text() == text
    again = uavrelay.read_plan(str(path))
    # The writer prints every double so that it reads back as the same double.
    np.testing.assert_array_equal(again.trajectory, plan.trajectory)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(again, name), getattr(plan, name))
    assert again.served_ids == plan.served_ids


def test_a_plan_file_written_by_the_cli_reads_back(tmp_path, tiny):
    path = tmp_path / "cli.plan.json"
    run_cli("solve", TINY, "-o", path, "--quiet")
    plan = uavrelay.read_plan(str(path))
    assert plan.to_json() == path.read_text()
    assert uavrelay.evaluate(tiny, plan)["valid"]


def test_setters_check_the_shape_and_the_evaluator_sees_the_change(tiny, tiny_fd):
    plan = tiny_fd.plan.copy()
    with pytest.raises(uavrelay.InputError, match=r"^uplink_bandwidth: expected an array of shape \(K, N\) = \(3, 30\), got \(30, 3\)"):
        plan.uplink_bandwidth = np.zeros((30, 3))
    with pytest.raises(uavrelay.InputError, match=r"^trajectory: expected an array of shape \(N, 2\)"):
        plan.trajectory = np.zeros(30)
    with pytest.raises(uavrelay.InputError, match="^served_ids: no device \"d9\""):
        plan.served_ids = ["d9"]
    # Withdraw every downlink resource: nothing is delivered, the claims become false.
    plan.downlink_bandwidth = np.zeros((3, 30))
    report = uavrelay.evaluate(tiny, plan)
    assert not report["valid"] and report["served"] == 0
    plan.served_ids = []
    report = uavrelay.evaluate(tiny, plan)
    assert report["valid"] and report["served"] == 0
    assert tiny_fd.plan.served_ids == ["d1", "d2", "d3"]  # the result's plan is untouched


def test_evaluate_is_the_dict_of_evaluate_json(tiny, tiny_fd, tmp_path):
    path = tmp_path / "plan.json"
    tiny_fd.plan.write(str(path))
    cli = json.loads(run_cli("evaluate", TINY, path, "--json").stdout)
    report = uavrelay.evaluate(tiny, tiny_fd.plan)
    assert report == cli
    for key in ("valid", "served", "served_throughput_mbit", "total_throughput_mbit", "max_cache_mbit",
                "violations", "devices"):
        assert key in report
    assert report["valid"] and report["served"] == 3
    assert tiny_fd.evaluation == report


def test_evaluate_an_invalid_plan_lists_the_violations(tiny):
    plan = uavrelay.read_plan(str(FIXTURES / "tiny-zero.plan.json"))
    plan.served_ids = ["d1"]  # a false claim: nothing is sent
    report = uavrelay.evaluate(tiny, plan)
    assert not report["valid"] and not report["claims_true"]
    assert report["violation_count"] == len(report["violations"]) >= 1
    assert any(v["constraint"] == "served-claim" for v in report["violation_details"])
    assert "served-claim" in uavrelay.evaluation_report(tiny, plan)


def test_simulate_is_the_dict_of_simulate_json_with_arrays(tiny, tmp_path):
    plan_path = FIXTURES / "sim-tiny.plan.json"
    plan = uavrelay.read_plan(str(plan_path))
    sim = uavrelay.simulate(tiny, plan, trials=400, seed=3)
    cli = json.loads(run_cli("simulate", TINY, plan_path, "--trials", 400, "--seed", 3, "--json").stdout)
    # Every key of the CLI's JSON, with the same values (lists there, numpy arrays here).
    for key, value in cli.items():
        assert key in sim, key
        if key == "served_distribution":
            assert isinstance(sim[key], np.ndarray) and sim[key].shape == (tiny.num_devices + 1,)
            np.testing.assert_array_equal(sim[key], value)
        else:
            assert sim[key] == value, key
    K = tiny.num_devices
    assert sim["device_ids"] == ["d1", "d2", "d3"]
    assert sim["delivery_probability"].shape == (K,) and sim["delivery_probability"].dtype == np.float64
    assert sim["device_planned_served"].dtype == np.bool_
    for k, device in enumerate(cli["devices"]):
        for name in ("data_mbit", "mean_uplink_mbit", "p05_downlink_mbit", "delivery_probability"):
            assert sim[name][k] == device[name], (name, k)
        assert sim["device_planned_served"][k] == device["planned_served"]


def test_simulate_options_are_checked(tiny):
    plan = uavrelay.read_plan(str(FIXTURES / "sim-tiny.plan.json"))
    with pytest.raises(uavrelay.InputError, match="^trials:"):
        uavrelay.simulate(tiny, plan, trials=0)
    with pytest.raises(uavrelay.InputError, match="^rician_k:"):
        uavrelay.simulate(tiny, plan, trials=10, rician_k=-1.0)
    with pytest.raises(uavrelay.InputError, match="^rician_k_db:"):
        uavrelay.simulate(tiny, plan, trials=10, rician_k=1.0, rician_k_db=3.0)
    with pytest.raises(uavrelay.InputError, match="^seed:"):
        uavrelay.simulate(tiny, plan, trials=10, seed=-3)
    rayleigh = uavrelay.simulate(tiny, plan, trials=10, rician_k_db=float("-inf"))
    assert rayleigh["rician_k"] == 0.0 and rayleigh["rician_k_db"] is None


def test_scenarios_and_plans_pickle_through_their_json(tiny, tiny_fd):
    # multiprocessing sends arguments pickled: the copy must be the same scenario and plan.
    scenario = pickle.loads(pickle.dumps(tiny))
    assert scenario.to_json() == tiny.to_json()
    plan = pickle.loads(pickle.dumps(tiny_fd.plan))
    assert plan.to_json() == tiny_fd.plan.to_json()
    np.testing.assert_array_equal(plan.trajectory, tiny_fd.plan.trajectory)
    assert uavrelay.evaluate(scenario, plan) == tiny_fd.evaluation
