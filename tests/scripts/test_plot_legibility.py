"""Legible sweep figures (scripts/plot_sweep.py): a t-based 95 % CI for small n, coinciding series
drawn side by side, limit-hit points ringed, legends outside the data. Hand-made rows, no solver."""
import math
import os
import sys

import pytest

SCRIPTS = os.path.join(os.environ.get("UAVRELAY_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")),
                       "scripts")
sys.path.insert(0, SCRIPTS)
import plot_sweep  # noqa: E402
from test_plot_sweep import row  # noqa: E402


def test_t_quantiles_are_students():
    # Standard table values, and the expansion beyond the table within its stated 1e-3.
    assert plot_sweep.t_quantile_975(1) == 12.706
    assert plot_sweep.t_quantile_975(2) == 4.303
    assert plot_sweep.t_quantile_975(19) == 2.093
    assert plot_sweep.t_quantile_975(40) == pytest.approx(2.021, abs=1e-3)
    assert plot_sweep.t_quantile_975(120) == pytest.approx(1.980, abs=1e-3)
    with pytest.raises(ValueError):
        plot_sweep.t_quantile_975(0)


def test_small_samples_get_wide_intervals():
    # 80, 90, 100: sample std 10, t(0.975, 2) = 4.303: CI 24.84, where 1.96 would give 11.3.
    mean, ci = plot_sweep.mean_ci([80.0, 90.0, 100.0])
    assert mean == pytest.approx(90.0)
    assert ci == pytest.approx(4.303 * 10.0 / math.sqrt(3), rel=1e-12)
    assert plot_sweep.mean_ci([5.0]) == (5.0, 0.0)


def test_coinciding_points_are_spread_and_others_stay():
    same = [(100.0, 50.0), (200.0, 75.0)]
    offsets = plot_sweep.coinciding_offsets([("FD", same), ("BFD1", list(same)), ("HD", [(100.0, 40.0), (200.0, 75.0)]),
                                             ("BHD1", [(100.0, 20.0), (200.0, 10.0)])], span=100.0, share=0.01)
    # At x 100 FD and BFD1 coincide; at x 200 FD, BFD1 and HD.
    assert offsets["FD"] == pytest.approx({100.0: -0.5, 200.0: -1.0})
    assert offsets["BFD1"] == pytest.approx({100.0: 0.5, 200.0: 0.0})
    assert offsets["HD"] == pytest.approx({100.0: 0.0, 200.0: 1.0})
    assert offsets["BHD1"] == {100.0: 0.0, 200.0: 0.0}
    # Within the tolerance counts as coinciding (close on the page), beyond it not.
    near = plot_sweep.coinciding_offsets([("a", [(1.0, 10.0)]), ("b", [(1.0, 10.4)])], span=1.0, tolerance=0.5)
    far = plot_sweep.coinciding_offsets([("a", [(1.0, 10.0)]), ("b", [(1.0, 10.6)])], span=1.0, tolerance=0.5)
    assert near["a"][1.0] < 0 < near["b"][1.0] and far == {"a": {1.0: 0.0}, "b": {1.0: 0.0}}


def test_limit_hits_count_the_runs_on_a_limit_per_point():
    rows = [row(100, "a", "FD", 1, 5, 8), row(100, "a", "FD", 2, 5, 8, status="time-limit"),
            row(100, "a", "FD", 3, 5, 8, status="iteration-limit"), row(200, "a", "FD", 1, 5, 8, status="killed-timeout"),
            row(200, "a", "HD", 1, 5, 8)]
    assert plot_sweep.limit_hits(rows, "none") == {("", "a", "FD"): {100.0: 2, 200.0: 1}}


def test_the_figure_spreads_coinciding_curves_rings_limits_and_keeps_the_legend_outside(tmp_path, monkeypatch):
    # FD and BFD1 serve the same at every point (they would hide each other); HD differs; one FD
    # run at C 200 stopped on the time limit.
    experiment = {"figure": "t", "title": "t", "x": {"param": "cache_mbit"}, "curves": [{"name": "a", "set": {"K": 10}}]}
    rows = []
    for seed in (1, 2):
        for x in (100, 200):
            status = "time-limit" if (x == 200 and seed == 2) else "converged"
            rows += [row(x, "a", "FD", seed, 5, 8, status=status), row(x, "a", "BFD1", seed, 5, 8),
                     row(x, "a", "HD", seed, 3, 8)]
    figures = []
    monkeypatch.setattr(plot_sweep.plt, "close", figures.append)
    plot_sweep.plot_lines(experiment, rows, str(tmp_path / "t.png"))
    assert (tmp_path / "t.png").stat().st_size > 0
    (fig,) = [f for f in figures if isinstance(f, plot_sweep.plt.Figure)]
    (ax,) = fig.axes
    # errorbar() draws a container per series: its label and its data line.
    lines = {c.get_label(): c.lines[0] for c in ax.containers}
    fd = next(v for k, v in lines.items() if k.startswith("FD"))
    bfd1 = next(v for k, v in lines.items() if k.startswith("BFD1"))
    hd = next(v for k, v in lines.items() if k.startswith("HD"))
    assert list(fd.get_ydata()) == list(bfd1.get_ydata()) == [50.0, 50.0]
    assert fd.get_xdata()[0] != bfd1.get_xdata()[0], "coinciding curves drawn on top of each other"
    assert list(hd.get_xdata()) == [100.0, 200.0], "a curve that coincides with none was moved"
    assert "coinciding points side by side" in fig._suptitle.get_text()
    # The ring: one point, FD's at C 200.
    rings = [c for c in ax.collections if c.get_label() == "a run stopped on a limit"]
    assert len(rings) == 1 and rings[0].get_offsets().shape == (1, 2)
    assert rings[0].get_offsets()[0][1] == 50.0 and abs(rings[0].get_offsets()[0][0] - 200.0) < 5.0
    # The legend right of the axes: it covers no data.
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    assert ax.get_legend().get_window_extent(renderer).x0 >= ax.get_window_extent(renderer).x1
