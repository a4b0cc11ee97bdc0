"""uavrelay from Python: generate, solve FD and HD, evaluate, simulate, plot (docs/PYTHON.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py [OUT.png]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import uavrelay  # noqa: E402

scenario = uavrelay.generate("paper-default", seed=7, K=8)   # any generator key as a keyword
fig, ax = plt.subplots(figsize=(6, 6))
for duplex in ("fd", "hd"):
    result = uavrelay.solve(scenario, duplex)
    report = uavrelay.evaluate(scenario, result.plan)          # the dict of `evaluate --json`
    sim = uavrelay.simulate(scenario, result.plan, trials=2000, seed=1)
    print(f"{duplex.upper()}: {result.status}, served {report['served']}/{scenario.num_devices}, "
          f"{report['served_throughput_mbit']:.1f} Mbit, mean delivered under fading "
          f"{sim['mean_served']:.2f}, worst P(delivery) {sim['delivery_probability'].min():.3f}")
    q = result.plan.trajectory                                 # (N, 2) metres
    ax.plot(q[:, 0], q[:, 1], ".-", label=f"{duplex.upper()} ({result.served} served)")
w = scenario.devices.positions_m                               # (K, 2) metres
ax.scatter(w[:, 0], w[:, 1], marker="s", color="k", label="devices")
ax.scatter(*scenario.gateway_m, marker="^", s=120, color="r", label="gateway")
ax.set(xlabel="x (m)", ylabel="y (m)", title=scenario.name, aspect="equal")
ax.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"
fig.savefig(out, dpi=120)
print("wrote", out)
