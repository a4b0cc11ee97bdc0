"""The delivery certificate from Python (settings delivery_target): the CLI's answer, the
certificate's fields, reproducibility from the seed, errors naming the setting."""

import json

import numpy as np
import pytest

import uavrelay
from conftest import run_cli

# Five devices under Rayleigh fading (rician_k_db -inf is not a generator value; -30 dB is G =
# 0.001, Rayleigh in all but name): the nominal plan delivers its devices about half the time.
REQUEST = dict(preset="paper-default", seed=3, K=5, N=40, end_min=20, end_max=30, rician_k_db=-30)


@pytest.fixture(scope="module")
def scenario():
    return uavrelay.generate(**REQUEST)


def test_solve_with_a_delivery_target_gives_the_cli_certificate(scenario, tmp_path):
    result = uavrelay.solve(scenario, settings={"delivery_target": 0.9})
    assert result.certified
    d = result.delivery
    assert d["target"] == 0.9
    # The count is exactly the claimed-served devices whose Wilson bound meets the target.
    served = set(result.plan.served_ids)
    ids = result.plan.device_ids
    expected = [i for i, lb in zip(ids, d["lower_bound"]) if lb >= 0.9 and i in served]
    assert d["guaranteed_ids"] == expected
    assert d["guaranteed"] == len(expected) >= 1
    assert np.all(d["lower_bound"] <= d["probability"])
    assert d["expected_delivered_devices"] == pytest.approx(d["probability"].sum(), rel=1e-12)
    # The command line finds the same plan and certificate.
    path = tmp_path / "s.json"
    scenario.write(str(path))
    out = tmp_path / "s.plan.json"
    stdout = run_cli("solve", path, "-o", out, "--quiet", "--set", "delivery_target=0.9").stdout
    assert f"guaranteed             {d['guaranteed']} devices" in stdout
    plan = json.loads(out.read_text())
    assert plan["delivery_target"] == 0.9
    assert plan["summary"]["guaranteed"] == d["guaranteed"]
    np.testing.assert_allclose([x["delivery_probability"] for x in plan["devices"]], d["probability"], rtol=0, atol=0)
    assert plan["provenance"]["delivery"]["trials"] == 10000
    assert uavrelay.read_plan(str(out)).delivery["guaranteed"] == d["guaranteed"]


def test_nominal_plans_carry_no_certificate_and_certify_delivery_is_reproducible(scenario):
    nominal = uavrelay.solve(scenario)
    assert nominal.delivery is None and nominal.plan.delivery is None
    a = uavrelay.certify_delivery(scenario, nominal.plan, 0.9, seed=5)
    b = uavrelay.certify_delivery(scenario, nominal.plan, 0.9, seed=5)
    np.testing.assert_array_equal(a.delivery["probability"], b.delivery["probability"])
    sim = uavrelay.simulate(scenario, nominal.plan, seed=5)
    np.testing.assert_array_equal(a.delivery["probability"], sim["delivery_probability"])


@pytest.mark.parametrize("value", [-0.1, 1.0, 1.5, float("nan"), "often"])
def test_bad_delivery_targets_name_the_setting(scenario, value):
    with pytest.raises(uavrelay.InputError, match="delivery_target"):
        uavrelay.solve(scenario, settings={"delivery_target": value})
    with pytest.raises(uavrelay.InputError):
        uavrelay.certify_delivery(scenario, uavrelay.equal_share_plan(scenario), value if isinstance(value, float) else 2.0)
