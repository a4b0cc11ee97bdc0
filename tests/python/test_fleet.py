"""Fleets in Python: fleet scenarios and plans read and written, trajectories as (M, N, 2) and
the association as (K,), the partitioned and joint solves certified by the fleet evaluator and
equal to the command line's plan, bad input named by its field."""

import json

import numpy as np
import pytest

import uavrelay
from conftest import run_cli

SMALL = dict(K=8, N=50, M=2, area=600, start_max=10, end_min=20, end_max=35)


@pytest.fixture(scope="module")
def fleet():
    return uavrelay.generate_fleet("fleet", seed=2, **SMALL)


@pytest.fixture(scope="module")
def solved(fleet):
    return uavrelay.solve_fleet(fleet, "fd", method="partitioned")


def test_generated_fleet_and_its_file_round_trip(fleet, tmp_path):
    assert fleet.num_uavs == 2 and fleet.num_devices == 8 and fleet.num_slots == 50
    assert fleet.uav_ids == ["u1", "u2"]
    assert [u["bandwidth_hz"] for u in fleet.uavs] == [10e6, 10e6]
    path = tmp_path / "fleet.json"
    fleet.write(str(path))
    back = uavrelay.read_fleet_scenario(str(path))
    assert back.to_json() == fleet.to_json()
    assert "uavs" in json.loads(path.read_text())


def test_partitioned_plan_arrays_and_certificate(fleet, solved, tmp_path):
    assert solved.certified, solved.message
    plan = solved.plan
    assert plan.trajectories.shape == (2, 50, 2) and plan.trajectories.dtype == np.float64
    assert plan.association.shape == (8,)
    assert set(plan.association.tolist()) <= {-1, 0, 1}
    evaluation = uavrelay.evaluate_fleet(fleet, plan)
    assert evaluation["valid"] and evaluation["served"] == solved.served
    assert solved.served <= solved.upper_bound <= 8
    # Through the file, the plan is the same and still valid.
    path = tmp_path / "plan.json"
    plan.write(str(path))
    back = uavrelay.read_fleet_plan(str(path))
    assert np.array_equal(back.trajectories, plan.trajectories)
    assert np.array_equal(back.association, plan.association)
    assert uavrelay.evaluate_fleet(fleet, back)["valid"]
    # UAV 0's part is a plan of its subscenario that the single-UAV evaluator passes.
    mine = plan.devices_of(0)
    sub = fleet.subscenario(0, mine)
    assert uavrelay.evaluate(sub, plan.uav_plan(0))["valid"]


def test_python_and_cli_give_the_same_plan(fleet, tmp_path):
    scenario_path = tmp_path / "fleet.json"
    fleet.write(str(scenario_path))
    # The file rounds dBm values to 12 digits: both solve the scenario as the file has it.
    solved = uavrelay.solve_fleet(uavrelay.read_fleet_scenario(str(scenario_path)), "fd")
    plan_path = tmp_path / "cli.plan.json"
    # The default method on both sides: the joint one (sca).
    run_cli("solve", str(scenario_path), "-q", "-o", str(plan_path))
    cli_plan = uavrelay.read_fleet_plan(str(plan_path))
    assert np.array_equal(cli_plan.trajectories, solved.plan.trajectories)
    assert np.array_equal(cli_plan.association, solved.plan.association)
    assert cli_plan.served_ids == solved.plan.served_ids


def test_joint_solve_is_certified_and_serves_at_least_partitioned():
    # One altitude for both UAVs, so that the joint method's separation rows matter.
    fleet = uavrelay.generate_fleet("fleet", seed=2, uav_altitude_step_m=0, **SMALL)
    partitioned = uavrelay.solve_fleet(fleet, "hd", method="partitioned")
    joint = uavrelay.solve_fleet(fleet, "hd", method="sca")
    assert joint.certified and joint.plan.method == "sca"
    assert uavrelay.evaluate_fleet(fleet, joint.plan)["valid"]
    assert joint.served >= partitioned.served


def test_setters_check_shapes_and_the_evaluator_sees_the_change():
    # One altitude for both UAVs (the generator layers them 10 m apart by default).
    fleet = uavrelay.generate_fleet("fleet", seed=2, uav_altitude_step_m=0, **SMALL)
    plan = uavrelay.empty_fleet_plan(fleet, "fd")
    assert (plan.association == -1).all()
    with pytest.raises(uavrelay.InputError, match="trajectories"):
        plan.trajectories = np.zeros((1, 50, 2))
    with pytest.raises(uavrelay.InputError, match=r"association\[0\]"):
        plan.association = np.full(8, 5)
    # Both UAVs on one point: the separation check names the pair.
    q = plan.trajectories
    q[1, 10] = q[0, 10]
    q[1, 9] = q[0, 9]
    q[1, 11] = q[0, 11]
    plan.trajectories = q
    evaluation = uavrelay.evaluate_fleet(fleet, plan)
    assert not evaluation["valid"]
    details = [d for d in evaluation["violation_details"] if d["constraint"] == "separation"]
    assert details and all(d["uav"] == "u1" and d["other_uav"] == "u2" for d in details)
    assert {d["slot"] for d in details} == {10, 11, 12}


def test_bad_input_names_the_field(fleet):
    with pytest.raises(uavrelay.InputError, match="set.M"):
        uavrelay.generate_fleet("fleet", seed=1, M=0)
    with pytest.raises(uavrelay.InputError, match="method"):
        uavrelay.solve_fleet(fleet, "fd", method="joint")
    text = json.loads(fleet.to_json())
    text["uavs"][1]["id"] = "u1"
    with pytest.raises(uavrelay.InputError, match=r"uavs\[1\].id"):
        uavrelay.fleet_scenario_from_json(json.dumps(text))


def test_fleet_bound_is_the_least_of_its_bounds(fleet):
    bound = uavrelay.fleet_bound(fleet, "fd")
    least = min(8, sum(bound["per_uav"]))
    if bound["coupled_upper_bound"] >= 0:
        assert bound["coupled_upper_bound"] <= 8
        least = min(least, bound["coupled_upper_bound"])
    assert bound["upper_bound"] == least


def test_simulate_fleet_counts_every_uav(fleet, solved):
    result = uavrelay.simulate_fleet(fleet, solved.plan, trials=100, seed=3)
    assert result["planned_served"] == solved.served
    assert len(result["devices"]) == fleet.num_devices
