"""uavrelay: UAV relay mission planning for emergency IoT networks.

The C++ library as a Python package (docs/PYTHON.md)::

    import uavrelay
    scenario = uavrelay.generate("paper-default", seed=7, K=10)
    result = uavrelay.solve(scenario, duplex="hd")
    result.plan.trajectory          # numpy (N, 2), metres
    uavrelay.evaluate(scenario, result.plan)["served"]
"""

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
    read_fleet_plan,
    read_fleet_scenario,
    read_plan,
    read_scenario,
    setting_keys,
    simulate,
    simulate_fleet,
    solve,
    solve_fleet,
)

__all__ = [
    "Devices",
    "FleetPlan",
    "FleetScenario",
    "FleetSolveResult",
    "InputError",
    "IoError",
    "Plan",
    "Scenario",
    "SolveResult",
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
    "read_fleet_plan",
    "read_fleet_scenario",
    "read_plan",
    "read_scenario",
    "setting_keys",
    "simulate",
    "simulate_fleet",
    "solve",
    "solve_fleet",
]
