"""Bad input raises uavrelay.InputError with the CLI's message: the field named."""

import pytest

import uavrelay
from conftest import FIXTURES, TINY, run_cli

BAD_SCENARIOS = [
    ("malformed.scenario.json", "slot_s"),
    ("truncated.scenario.json", "devices[1].data_mbit"),
    ("nan.scenario.json", "devices[1].data_mbit"),
    ("overflow.scenario.json", "uav.cache_mbit"),
    ("string-number.scenario.json", "devices[0].data_mbit"),
    ("missing-field.scenario.json", "slot_s"),
    ("negative-data.scenario.json", "devices[2].data_mbit"),
    ("window-past-end.scenario.json", "devices[1].end_slot"),
    ("window-reversed.scenario.json", "devices[0].end_slot"),
    ("unreachable.scenario.json", "uav.end_m"),
    ("duplicate-id.scenario.json", "devices[2].id"),
]


def cli_errors(*args):
    """The CLI's error lines without their 'error: ' prefix; the exit code must be 2."""
    completed = run_cli(*args, check=False)
    assert completed.returncode == 2, completed.stderr
    return [line[len("error: "):] for line in completed.stderr.splitlines() if line.startswith("error: ")]


@pytest.mark.parametrize("name, field", BAD_SCENARIOS)
def test_bad_scenario_files(name, field):
    path = str(FIXTURES / name)
    with pytest.raises(uavrelay.InputError) as error:
        uavrelay.read_scenario(path)
    assert isinstance(error.value, ValueError)
    assert error.value.problems[0][0] == field
    assert str(error.value).startswith(field + ": ")
    # The same message as `uavrelay evaluate` prints (one problem a line).
    assert str(error.value).splitlines() == cli_errors("evaluate", path, FIXTURES / "tiny-zero.plan.json")


def test_bad_scenario_text_names_the_field():
    text = (FIXTURES / "negative-data.scenario.json").read_text()
    with pytest.raises(uavrelay.InputError, match=r"^devices\[2\]\.data_mbit: must be > 0, got -5$"):
        uavrelay.Scenario.from_json(text)


def test_missing_file_names_the_path(tmp_path):
    path = str(tmp_path / "no-such-scenario.json")
    with pytest.raises(uavrelay.InputError, match="no-such-scenario.json: cannot open"):
        uavrelay.read_scenario(path)
    with pytest.raises(uavrelay.InputError, match="no-such-scenario.json: cannot open"):
        uavrelay.read_plan(path)


@pytest.mark.parametrize("name, field", [
    ("bad-length.plan.json", "devices[1].uplink_power_w"),
    ("null-value.plan.json", "devices[2].uplink_power_w[17]"),
])
def test_bad_plan_files(tiny, name, field):
    path = FIXTURES / name
    with pytest.raises(uavrelay.InputError) as error:
        uavrelay.evaluate(tiny, uavrelay.read_plan(str(path)))
    assert str(error.value).startswith(field + ": ")
    assert str(error.value).splitlines() == cli_errors("evaluate", TINY, path)


def test_a_plan_of_another_scenario_is_rejected_by_evaluate(tiny_fd):
    other = uavrelay.generate("paper-default", seed=1, K=4)
    with pytest.raises(uavrelay.InputError):
        uavrelay.evaluate(other, tiny_fd.plan)
    with pytest.raises(uavrelay.InputError):
        uavrelay.simulate(other, tiny_fd.plan, trials=10)


def test_unwritable_output_raises(tiny, tiny_fd):
    with pytest.raises(uavrelay.IoError, match="cannot open file for writing"):
        tiny.write("/nonexistent-dir/x.json")
    with pytest.raises(uavrelay.IoError, match="cannot open file for writing"):
        tiny_fd.plan.write("/nonexistent-dir/x.plan.json")
