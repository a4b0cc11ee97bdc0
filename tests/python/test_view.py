"""The slot-by-slot view from Python: plan_rates as (K, N) arrays that add up to the evaluator's
bits, per_slot as `evaluate --per-slot`, and Plan.view (the page of `uavrelay view`) for notebooks."""

import html
import json

import numpy as np
import pytest

import uavrelay
from conftest import FIXTURES, TINY, run_cli

# Bits are sums of 30 rates times 0.5 s, of size ~1e7: rounding ~1e-8 bit; the evaluator's JSON
# prints Mbit with 17 digits. 1e-6 Mbit (1 bit) is far above both and far below any real difference.
MBIT_TOL = 1e-6


@pytest.fixture(scope="module")
def sim_plan():
    return uavrelay.read_plan(str(FIXTURES / "sim-tiny.plan.json"))


def test_plan_rates_are_k_by_n_and_add_up_to_the_evaluators_bits(tiny, sim_plan):
    uplink, downlink = uavrelay.plan_rates(tiny, sim_plan)
    assert uplink.shape == (3, 30) and downlink.shape == (3, 30)
    assert uplink.dtype == np.float64 and downlink.dtype == np.float64
    verdict = uavrelay.evaluate(tiny, sim_plan)
    for k, device in enumerate(verdict["devices"]):
        assert uplink[k].sum() * tiny.slot_s / 1e6 == pytest.approx(device["uplink_mbit"], abs=MBIT_TOL)
        assert downlink[k].sum() * tiny.slot_s / 1e6 == pytest.approx(device["downlink_mbit"], abs=MBIT_TOL)
    # Zero outside the windows (FD: uplink s_k..e_k, downlink e_k+1..N; 1-based).
    windows = tiny.windows("fd")
    for k in range(3):
        outside_up = np.ones(30, bool)
        outside_up[windows["uplink_first"][k] - 1:windows["uplink_last"][k]] = False
        assert not uplink[k][outside_up].any()
        assert not downlink[k][: windows["downlink_first"][k] - 1].any()


def test_plan_rates_refuse_a_plan_of_another_shape(sim_plan):
    other = uavrelay.generate("paper-default", seed=1, K=4)
    with pytest.raises(uavrelay.InputError):
        uavrelay.plan_rates(other, sim_plan)


def test_per_slot_matches_the_cli_table(tiny, sim_plan):
    table = uavrelay.per_slot(tiny, sim_plan)
    cli = json.loads(run_cli("evaluate", TINY, FIXTURES / "sim-tiny.plan.json", "--per-slot", "--json").stdout)
    assert table["device_ids"] == ["d1", "d2", "d3"]
    assert table["served"] == cli["served"] == 3
    for k, device in enumerate(cli["devices"]):
        assert table["state"][k] == device["state"]
        for name in ("uplink_bps", "downlink_bps", "held_bits", "delivered_bits"):
            np.testing.assert_allclose(table[name][k], device[name], rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(table["cache_bits"], cli["cache_bits"][0], rtol=1e-12, atol=1e-6)
    # The cache is the sum of what every device has the UAV hold (the evaluator's cache).
    np.testing.assert_allclose(table["held_bits"].sum(axis=0), table["cache_bits"], rtol=1e-9, atol=1e-3)


def test_plan_view_is_the_page_and_shows_in_a_notebook(tiny, sim_plan, tmp_path):
    view = sim_plan.view(tiny)
    assert isinstance(view, uavrelay.MissionView)
    assert view.html.startswith("<!DOCTYPE html>") and "http" not in view.html
    assert view.html == uavrelay.view_html(tiny, sim_plan)
    shown = view._repr_html_()
    assert shown.startswith("<iframe srcdoc=") and 'sandbox="allow-scripts"' in shown
    assert html.unescape(shown.split('srcdoc="', 1)[1].split('" style=', 1)[0]) == view.html
    path = tmp_path / "mission.html"
    view.save(str(path))
    assert path.read_text(encoding="utf-8") == view.html


def test_an_invalid_plan_is_refused_unless_allowed(tiny, sim_plan):
    plan = sim_plan.copy()
    plan.served_ids = ["d1", "d2"]  # d3 is served: a false claim
    with pytest.raises(uavrelay.InputError, match="unclaimed-served"):
        plan.view(tiny)
    assert '"valid":false' in plan.view(tiny, allow_invalid=True).html



def page_data(page):
    start = page.index('<script id="mission-data" type="application/json">')
    start = page.index(">", start) + 1
    return json.loads(page[start:page.index("</script>", start)])


def test_fleet_plan_view_draws_every_uav_and_each_devices_own():
    fleet = uavrelay.generate_fleet("fleet", seed=2, K=8, N=50, M=2, area=600, start_max=10, end_min=20, end_max=35)
    solved = uavrelay.solve_fleet(fleet, "fd", method="partitioned")
    assert solved.certified, solved.message
    plan = solved.plan
    data = page_data(plan.view(fleet).html)
    assert [u["id"] for u in data["uavs"]] == ["u1", "u2"]
    # 7 significant digits on the page (docs/VIEW.md): 1e-6 relative of ~600 m.
    np.testing.assert_allclose(np.array([u["trajectory_m"] for u in data["uavs"]]), plan.trajectories, rtol=1e-6,
                               atol=1e-9)
    assert [d["uav"] for d in data["devices"]] == list(plan.association)
    served = uavrelay.evaluate_fleet(fleet, plan)["served"]
    assert data["evaluation"]["served"] == served > 0
    delivered = data["states"].index("delivered")
    assert sum(d["state"][-1] == delivered for d in data["devices"]) == served


def test_an_invalid_fleet_plan_is_refused_unless_allowed():
    fleet = uavrelay.read_fleet_scenario(str(FIXTURES / "fleet-tiny-sep15.scenario.json"))
    plan = uavrelay.read_fleet_plan(str(FIXTURES / "fleet-tiny-too-close.plan.json"))  # 10 m apart, 15 m needed
    with pytest.raises(uavrelay.InputError, match="separation"):
        plan.view(fleet)
    assert page_data(plan.view(fleet, allow_invalid=True).html)["evaluation"]["valid"] is False
