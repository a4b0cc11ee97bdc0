"""uavrelay: UAV relay mission planning for emergency IoT networks.

The C++ library as a Python package (docs/PYTHON.md)::

    import uavrelay
    scenario = uavrelay.generate("paper-default", seed=7, K=10)
    result = uavrelay.solve(scenario, duplex="hd")
    result.plan.trajectory          # numpy (N, 2), metres
    uavrelay.evaluate(scenario, result.plan)["served"]
    result.plan.view(scenario)      # the mission page; a notebook shows it (docs/VIEW.md)
"""

import html as _html

from ._uavrelay import (  # noqa: F401  (the public API)
    __version__,
    Devices,
    FleetPlan,
    FleetScenario,
    FleetSolveResult,
    InputError,
    IoError,
    Plan,
    Scenario,
    SolveResult,
    certify_delivery,
    empty_fleet_plan,
    equal_share_plan,
    evaluate,
    evaluate_fleet,
    evaluation_report,
    fleet_bound,
    fleet_from_scenario,
    fleet_plan_from_json,
    fleet_scenario_from_json,
    generate,
    generate_fleet,
    generator_keys,
    generator_presets,
    per_slot,
    plan_rates,
    read_fleet_plan,
    read_fleet_scenario,
    read_plan,
    read_scenario,
    setting_keys,
    simulate,
    simulate_fleet,
    solve,
    view_html,
    solve_fleet,
)

__all__ = [
    "Devices",
    "MissionView",
    "FleetPlan",
    "FleetScenario",
    "FleetSolveResult",
    "InputError",
    "IoError",
    "Plan",
    "Scenario",
    "SolveResult",
    "certify_delivery",
    "empty_fleet_plan",
    "equal_share_plan",
    "evaluate",
    "evaluate_fleet",
    "evaluation_report",
    "fleet_bound",
    "fleet_from_scenario",
    "fleet_plan_from_json",
    "fleet_scenario_from_json",
    "generate",
    "generate_fleet",
    "generator_keys",
    "generator_presets",
    "per_slot",
    "plan_rates",
    "read_fleet_plan",
    "read_fleet_scenario",
    "read_plan",
    "read_scenario",
    "setting_keys",
    "simulate",
    "simulate_fleet",
    "solve",
    "view_html",
    "solve_fleet",
]


class MissionView:
    """The page of `uavrelay view` for one plan: ``.html`` is the whole self-contained HTML
    document, ``save(path)`` writes it, and a notebook shows it inline (``_repr_html_``, in
    an iframe so that its script and style stay apart from the notebook's)."""

    def __init__(self, html, height=900):
        self.html = html
        self.height = height

    def save(self, path):
        """Writes the page to `path` (a str or path-like)."""
        with open(path, "w", encoding="utf-8") as out:
            out.write(self.html)

    def _repr_html_(self):
        return ('<iframe srcdoc="%s" style="width:100%%;height:%dpx;border:1px solid #dfe4ea;border-radius:6px" '
                'sandbox="allow-scripts"></iframe>' % (_html.escape(self.html, quote=True), self.height))

    def __repr__(self):
        return "<uavrelay.MissionView: %d characters of HTML>" % len(self.html)


def _plan_view(self, scenario, allow_invalid=False):
    """The mission page of this plan (a MissionView); an invalid plan raises InputError
    unless allow_invalid=True."""
    return MissionView(view_html(scenario, self, allow_invalid=allow_invalid))


Plan.view = _plan_view
FleetPlan.view = _plan_view  # view_html takes a FleetScenario and a FleetPlan too
