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
    InputError,
    IoError,
    Plan,
    Scenario,
    SolveResult,
    certify_delivery,
    equal_share_plan,
    evaluate,
    evaluation_report,
    generate,
    generator_keys,
    generator_presets,
    read_plan,
    read_scenario,
    setting_keys,
    simulate,
    solve,
)

__all__ = [
    "Devices",
    "InputError",
    "IoError",
    "Plan",
    "Scenario",
    "SolveResult",
    "certify_delivery",
    "equal_share_plan",
    "evaluate",
    "evaluation_report",
    "generate",
    "generator_keys",
    "generator_presets",
    "read_plan",
    "read_scenario",
    "setting_keys",
    "simulate",
    "solve",
]
