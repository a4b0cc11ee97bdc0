"""Scenarios: reading, attributes (shapes, dtypes, units), JSON round trips, the generator."""

import json

import numpy as np
import pytest

import uavrelay
from conftest import TINY, run_cli


def test_attributes_of_the_tiny_example(tiny):
    document = json.loads(TINY.read_text())
    assert tiny.name == "example-tiny"
    assert tiny.num_devices == 3 and tiny.num_slots == 30
    assert tiny.slot_s == 0.5
    np.testing.assert_array_equal(tiny.gateway_m, [0.0, 500.0])
    np.testing.assert_array_equal(tiny.start_m, document["uav"]["start_m"])
    np.testing.assert_array_equal(tiny.end_m, document["uav"]["end_m"])
    assert tiny.cache_mbit == pytest.approx(1000.0, rel=1e-12)   # unit conversion bits <-> Mbit only
    assert tiny.uav_power_w == pytest.approx(10 ** ((18.0 - 30) / 10), rel=1e-12)  # 18 dBm

    devices = tiny.devices
    assert len(devices) == 3
    assert devices.ids == ["d1", "d2", "d3"]
    assert devices.positions_m.shape == (3, 2) and devices.positions_m.dtype == np.float64
    np.testing.assert_array_equal(devices.positions_m, [d["position_m"] for d in document["devices"]])
    assert devices.data_mbit.shape == (3,) and devices.data_mbit.dtype == np.float64
    np.testing.assert_allclose(devices.data_mbit, [d["data_mbit"] for d in document["devices"]], rtol=1e-12)
    assert devices.start_slot.dtype == np.int32 and devices.end_slot.dtype == np.int32
    np.testing.assert_array_equal(devices.start_slot, [5, 2, 3])
    np.testing.assert_array_equal(devices.end_slot, [14, 14, 16])
    np.testing.assert_allclose(devices.power_w, 0.01, rtol=1e-12)  # 10 dBm


def test_windows_follow_the_duplex_rule(tiny):
    # MODEL.md: uplink s_k..e_k; downlink FD e_k+1..N, HD e_max+1..N (e_max = 16 here).
    fd = tiny.windows("fd")
    hd = tiny.windows("hd")
    np.testing.assert_array_equal(fd["uplink_first"], [5, 2, 3])
    np.testing.assert_array_equal(fd["downlink_first"], [15, 15, 17])
    np.testing.assert_array_equal(hd["downlink_first"], [17, 17, 17])
    np.testing.assert_array_equal(hd["downlink_last"], [30, 30, 30])
    with pytest.raises(uavrelay.InputError, match="duplex"):
        tiny.windows("full")


def test_json_text_round_trip_is_exact(tiny):
    text = tiny.to_json()
    again = uavrelay.Scenario.from_json(text)
    assert again.to_json() == text
    # The example file was written by the library's writer: reading and writing it back gives
    # the same bytes.
    assert text == TINY.read_text()


def test_file_round_trip(tiny, tmp_path):
    path = tmp_path / "tiny.json"
    tiny.write(str(path))
    again = uavrelay.read_scenario(str(path))
    assert again.to_json() == tiny.to_json()
    np.testing.assert_array_equal(again.devices.positions_m, tiny.devices.positions_m)


def test_edit_through_json(tiny):
    document = json.loads(tiny.to_json())
    document["devices"][0]["data_mbit"] = 5.0
    edited = uavrelay.Scenario.from_json(json.dumps(document))
    assert edited.devices.data_mbit[0] == 5.0
    assert tiny.devices.data_mbit[0] != 5.0  # the original is untouched


def test_generate_matches_the_cli_generator(tmp_path):
    # Keyword arguments are the generator's --set keys (errors name them set.KEY, as the library
    # does); numbers are passed as the CLI's text.
    scenario = uavrelay.generate("fig10", seed=3, area=800, K=7, data_max_mbit=60.5)
    out = tmp_path / "cli.json"
    run_cli("generate", "--preset", "fig10", "--seed", 3, "--set", "area=800", "--set", "K=7",
            "--set", "data_max_mbit=60.5", "-o", out)
    assert scenario.to_json() == out.read_text()
    assert scenario.num_devices == 7


def test_generate_is_reproducible():
    a = uavrelay.generate("paper-default", seed=11, K=6)
    b = uavrelay.generate("paper-default", seed=11, K=6)
    c = uavrelay.generate("paper-default", seed=12, K=6)
    assert a.to_json() == b.to_json()
    assert a.to_json() != c.to_json()
    assert "paper-default" in uavrelay.generator_presets()
    assert "K" in uavrelay.generator_keys()


@pytest.mark.parametrize("kwargs, field", [
    (dict(K="many"), "set.K"),
    (dict(bogus=1), "set.bogus"),
    (dict(end_max=80), "set.end_max"),
    (dict(K=[1, 2]), "set.K"),
])
def test_generate_errors_name_the_key(kwargs, field):
    with pytest.raises(uavrelay.InputError) as error:
        uavrelay.generate("paper-default", seed=1, **kwargs)
    assert str(error.value).startswith(field + ":")


@pytest.mark.parametrize("seed", [-1, 2 ** 64, 1.5, "7"])
def test_generate_rejects_bad_seeds(seed):
    with pytest.raises(uavrelay.InputError, match="^seed:"):
        uavrelay.generate("paper-default", seed=seed)
