"""scripts/plot_plan.py on a fleet plan: every UAV's trajectory in its own colour, each device in
its UAV's colour (grey when it has none), the legend below the map, and a clear error when the
plan's UAVs are not the scenario's. Hand-made files, no solver."""
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

SCRIPTS = os.path.join(os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                       "scripts")
sys.path.insert(0, SCRIPTS)
import plot_plan  # noqa: E402

SLOTS = 4


def device(ident, x, y):
    return {"id": ident, "position_m": [x, y], "data_mbit": 1.0, "start_slot": 1, "end_slot": 3, "power_dbm": 20.0}


SCENARIO = {
    "format": "uavrelay-scenario/1", "name": "two", "slots": SLOTS, "slot_s": 1.0, "gateway_m": [0.0, 100.0],
    "uavs": [{"id": "u1", "start_m": [0.0, 0.0], "end_m": [30.0, 0.0]},
             {"id": "u2", "start_m": [0.0, 50.0], "end_m": [30.0, 50.0]}],
    "devices": [device("a", 10, 5), device("b", 20, 45), device("c", 25, 60), device("z", 50, 50)],
}


def line(y):
    return [[10.0 * n, y] for n in range(SLOTS)]


def plan_device(ident, uav, served):
    zeros = [0.0] * SLOTS
    return {"id": ident, "uav": uav, "served": served, "uplink_bandwidth": zeros, "uplink_power_w": zeros,
            "downlink_bandwidth": zeros, "downlink_power_w": zeros}


PLAN = {"format": "uavrelay-plan/1", "scenario": "two", "duplex": "fd", "objective": "max-served",
        "method": "partitioned", "uavs": [{"id": "u1", "trajectory_m": line(0.0)}, {"id": "u2", "trajectory_m": line(50.0)}],
        "devices": [plan_device("a", "u1", True), plan_device("b", "u2", True), plan_device("c", "u2", False),
                    plan_device("z", None, False)]}


def rgb(color):
    return tuple(round(v, 3) for v in matplotlib.colors.to_rgb(color))


def test_each_uav_and_its_devices_share_a_colour_and_devices_without_one_are_grey():
    fig, ax = plt.subplots()
    limits = plot_plan.square_limits([(0, 0), (50, 100)])
    plot_plan.draw_fleet(ax, SCENARIO, PLAN, "FD", limits, "plan.json")
    # One trajectory line per UAV, in its own colour, through its own points.
    paths = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-" and len(ln.get_xdata()) == SLOTS]
    assert len(paths) == 2
    assert [list(p.get_ydata()) for p in paths] == [[0.0] * SLOTS, [50.0] * SLOTS]
    colours = [rgb(p.get_color()) for p in paths]
    assert colours[0] != colours[1]
    assert paths[0].get_label().startswith("UAV u1: 1 of 1 served")
    assert paths[1].get_label().startswith("UAV u2: 1 of 2 served")

    # Every drawn device marker: its position -> its colour (face, or edge when hollow).
    drawn = {}
    for c in ax.collections:
        offsets = c.get_offsets()
        faces, edges = c.get_facecolors(), c.get_edgecolors()
        for i, (x, y) in enumerate(offsets):
            face = faces[i % len(faces)] if len(faces) else None
            hollow = face is None or face[3] == 0
            colour = (edges[i % len(edges)] if hollow else face)[:3]
            drawn.setdefault((float(x), float(y)), []).append(tuple(round(float(v), 3) for v in colour))
    assert colours[0] in drawn[(10.0, 5.0)], "device a is not in u1's colour"
    assert colours[1] in drawn[(20.0, 45.0)], "device b is not in u2's colour"
    assert colours[1] in drawn[(25.0, 60.0)], "device c (unserved) is not in u2's colour"
    assert drawn[(50.0, 50.0)] == [rgb(plot_plan.NO_UAV_COLOR)], "the device with no UAV is not grey"
    assert "2 / 4 by 2 UAVs" in ax.get_title()

    # The legend is below the axes: it covers none of the map.
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    assert ax.get_legend().get_window_extent(renderer).y1 <= ax.get_window_extent(renderer).y0
    plt.close(fig)


def write_files(tmp_path, plan):
    (tmp_path / "s.json").write_text(json.dumps(SCENARIO))
    (tmp_path / "p.json").write_text(json.dumps(plan))
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_plan.py"), str(tmp_path / "s.json"),
                           str(tmp_path / "p.json"), "-o", str(tmp_path / "out.png")],
                          capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))


def test_the_script_draws_a_fleet_plan_and_names_a_wrong_uav(tmp_path):
    done = write_files(tmp_path, PLAN)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out.png").stat().st_size > 10000
    wrong = json.loads(json.dumps(PLAN))
    wrong["devices"][1]["uav"] = "u9"
    done = write_files(tmp_path, wrong)
    assert done.returncode != 0
    assert "devices[1].uav: no UAV named 'u9'" in done.stderr
    assert "Traceback" not in done.stderr
