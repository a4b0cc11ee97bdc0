#!/usr/bin/python3
"""Draw the UAV trajectory of one or more plans over their scenario (like the paper's Fig. 3).

    /usr/bin/python3 scripts/plot_plan.py SCENARIO PLAN [PLAN ...] -o OUT.png [--labels FD,HD]

One panel per plan, side by side: the gateway (GW), the devices (filled when the plan claims
them served, hollow when not), the start and end points, and the trajectory as a line with one
dot per slot. Devices carry their ids as small labels. Fleet files (a scenario and plans with
"uavs"): every UAV's trajectory, start and end in its own colour, each device in the colour of
the UAV it is associated with (grey: none). The legend is below the map, never over it. Needs
only matplotlib (Agg backend).
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load_json(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        sys.exit(f"plot_plan.py: {path}: cannot open the {what}: {e.strerror}")
    except json.JSONDecodeError as e:
        sys.exit(f"plot_plan.py: {path}: not valid JSON ({e})")


def point(p, where):
    if not (isinstance(p, (list, tuple)) and len(p) == 2):
        sys.exit(f"plot_plan.py: {where}: expected [x, y], got {p!r}")
    return float(p[0]), float(p[1])


def square_limits(points):
    """A square view holding every point: 0..x when all points are in the first quadrant
    (the generator's area is 0..x with the gateway at (0, x)), with a small margin."""
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    lo = min(0.0, min(xs), min(ys))
    hi = max(max(xs), max(ys))
    if hi <= lo:
        hi = lo + 1.0
    margin = 0.04 * (hi - lo)
    return lo - margin, hi + margin


def panel_label(index, count, text):
    return f"({chr(ord('a') + index)}) {text}" if count > 1 else text


def default_label(plan):
    duplex = str(plan.get("duplex", "?")).upper()
    method = plan.get("method", "")
    objective = plan.get("objective", "")
    parts = [duplex]
    if method and method != "sca":
        parts.append(method)
    if objective and objective != "max-served":
        parts.append(objective)
    return ", ".join(parts)


def draw(ax, scenario, plan, title, limits):
    gateway = point(scenario["gateway_m"], "scenario gateway_m")
    start = point(scenario["uav"]["start_m"], "scenario uav.start_m")
    end = point(scenario["uav"]["end_m"], "scenario uav.end_m")
    devices = scenario["devices"]
    traj = [point(q, f"plan trajectory_m[{i}]") for i, q in enumerate(plan["trajectory_m"])]
    claims = {d.get("id"): bool(d.get("served", False)) for d in plan.get("devices", [])}

    served = [d for d in devices if claims.get(d["id"], False)]
    unserved = [d for d in devices if not claims.get(d["id"], False)]

    # Trajectory: a line with one dot per slot.
    ax.plot([q[0] for q in traj], [q[1] for q in traj], "-", color="tab:blue", lw=1.4, zorder=2,
            label="UAV trajectory")
    ax.plot([q[0] for q in traj], [q[1] for q in traj], "o", color="tab:blue", ms=2.6, zorder=3,
            label=f"UAV position per slot ({len(traj)} slots)")

    # Devices.
    if served:
        ax.scatter([d["position_m"][0] for d in served], [d["position_m"][1] for d in served], s=36,
                   marker="o", color="tab:green", edgecolors="darkgreen", zorder=4,
                   label=f"served device ({len(served)})")
    if unserved:
        ax.scatter([d["position_m"][0] for d in unserved], [d["position_m"][1] for d in unserved], s=36,
                   marker="s", facecolors="none", edgecolors="tab:red", linewidths=1.2, zorder=4,
                   label=f"unserved device ({len(unserved)})")
    # Ids: up-right of the marker, unless another device is close: then away from it.
    positions = [point(d["position_m"], f"device {d.get('id')} position_m") for d in devices]
    near = 0.08 * (limits[1] - limits[0])
    landmarks = [gateway, start, end]
    for i, d in enumerate(devices):
        x, y = positions[i]
        dx, dy = 0.7071, 0.7071
        others = [(math.hypot(ox - x, oy - y), ox, oy)
                  for j, (ox, oy) in enumerate(positions + landmarks) if j != i]
        if others:
            dist, ox, oy = min(others)
            if 0 < dist < near:
                dx, dy = (x - ox) / dist, (y - oy) / dist
        ax.annotate(str(d["id"]), (x, y), xytext=(6 * dx, 6 * dy), textcoords="offset points", fontsize=6.5,
                    color="0.25", zorder=5, ha="left" if dx >= -0.3 else "right",
                    va="bottom" if dy >= -0.3 else "top")

    # Gateway, start and end.
    ax.scatter([gateway[0]], [gateway[1]], s=150, marker="^", color="black", zorder=6, label="gateway (GW)")
    ax.annotate("GW", gateway, xytext=(8, -4), textcoords="offset points", fontsize=10, fontweight="bold")
    ax.scatter([start[0]], [start[1]], s=110, marker="*", color="gold", edgecolors="black", linewidths=0.8,
               zorder=6, label="start $q_I$")
    ax.scatter([end[0]], [end[1]], s=70, marker="D", color="tab:purple", edgecolors="black", linewidths=0.8,
               zorder=6, label="end $q_F$")

    ax.set_xlim(*limits)
    ax.set_ylim(*limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_title(f"{title}: served {len(served)} / {len(devices)}")
    # Below the map, never over the devices or the path.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, fontsize=7.5, frameon=False)


# UAV colours of a fleet: none of them the grey of the devices without a UAV.
FLEET_COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
                "tab:cyan", "tab:red"]
NO_UAV_COLOR = "0.55"


def fleet_color(m):
    return FLEET_COLORS[m % len(FLEET_COLORS)]


def fleet_uavs(scenario):
    """[(id, start, end)] of a fleet scenario, or of a one-UAV scenario as a fleet of one."""
    if "uavs" in scenario:
        return [(str(u.get("id", f"u{m + 1}")), point(u.get("start_m"), f"scenario uavs[{m}].start_m"),
                 point(u.get("end_m"), f"scenario uavs[{m}].end_m")) for m, u in enumerate(scenario["uavs"])]
    return [("u1", point(scenario["uav"]["start_m"], "scenario uav.start_m"),
             point(scenario["uav"]["end_m"], "scenario uav.end_m"))]


def fleet_trajectories(plan, uavs, where):
    """Every UAV's trajectory (scenario order) and device id -> UAV index (None: no UAV) of a
    fleet plan, or of a one-UAV plan over a fleet of one."""
    if "uavs" not in plan:
        if len(uavs) != 1:
            sys.exit(f"plot_plan.py: {where}: a one-UAV plan (trajectory_m) over a fleet of {len(uavs)} UAVs")
        return ([[point(q, f"{where} trajectory_m[{i}]") for i, q in enumerate(plan.get("trajectory_m", []))]],
                {d.get("id"): 0 for d in plan.get("devices", [])})
    ids = [u.get("id") for u in plan["uavs"]]
    if ids != [u[0] for u in uavs]:
        sys.exit(f"plot_plan.py: {where}: uavs {ids} do not match the scenario's {[u[0] for u in uavs]}")
    trajectories = [[point(q, f"{where} uavs[{m}].trajectory_m[{i}]") for i, q in enumerate(u.get("trajectory_m", []))]
                    for m, u in enumerate(plan["uavs"])]
    association = {}
    for k, d in enumerate(plan.get("devices", [])):
        uav = d.get("uav")
        if uav is not None and uav not in ids:
            sys.exit(f"plot_plan.py: {where}: devices[{k}].uav: no UAV named {uav!r}")
        association[d.get("id")] = None if uav is None else ids.index(uav)
    return trajectories, association


def draw_fleet(ax, scenario, plan, title, limits, where):
    """One panel of a fleet plan: each UAV and its devices in the UAV's colour (filled: claimed
    served, hollow: not), devices without a UAV grey."""
    gateway = point(scenario["gateway_m"], "scenario gateway_m")
    uavs = fleet_uavs(scenario)
    trajectories, association = fleet_trajectories(plan, uavs, where)
    devices = scenario["devices"]
    claims = {d.get("id"): bool(d.get("served", False)) for d in plan.get("devices", [])}
    served_total = 0
    for m, (uav_id, start, end) in enumerate(uavs):
        color = fleet_color(m)
        traj = trajectories[m]
        mine = [d for d in devices if association.get(d["id"]) == m]
        served = [d for d in mine if claims.get(d["id"], False)]
        served_total += len(served)
        ax.plot([q[0] for q in traj], [q[1] for q in traj], "-", color=color, lw=1.5, zorder=2,
                label=f"UAV {uav_id}: {len(served)} of {len(mine)} served")
        ax.plot([q[0] for q in traj], [q[1] for q in traj], "o", color=color, ms=2.2, zorder=3)
        if served:
            ax.scatter([d["position_m"][0] for d in served], [d["position_m"][1] for d in served], s=34, marker="o",
                       color=color, edgecolors="black", linewidths=0.5, zorder=4)
        missed = [d for d in mine if not claims.get(d["id"], False)]
        if missed:
            ax.scatter([d["position_m"][0] for d in missed], [d["position_m"][1] for d in missed], s=34, marker="s",
                       facecolors="none", edgecolors=color, linewidths=1.3, zorder=4)
        ax.scatter([start[0]], [start[1]], s=110, marker="*", color=color, edgecolors="black", linewidths=0.7,
                   zorder=6)
        ax.scatter([end[0]], [end[1]], s=60, marker="D", color=color, edgecolors="black", linewidths=0.7, zorder=6)
    alone = [d for d in devices if association.get(d["id"]) is None]
    if alone:
        ax.scatter([d["position_m"][0] for d in alone], [d["position_m"][1] for d in alone], s=30, marker="x",
                   color=NO_UAV_COLOR, linewidths=1.2, zorder=4, label=f"device with no UAV ({len(alone)})")
    # Marker keys in neutral colours: the colour says which UAV, the shape what happened.
    ax.scatter([], [], s=34, marker="o", color="0.35", edgecolors="black", linewidths=0.5,
               label="served device (its UAV's colour)")
    ax.scatter([], [], s=34, marker="s", facecolors="none", edgecolors="0.35", linewidths=1.3,
               label="unserved device")
    ax.scatter([], [], s=110, marker="*", color="0.8", edgecolors="black", linewidths=0.7, label="start $q_I^m$")
    ax.scatter([], [], s=60, marker="D", color="0.8", edgecolors="black", linewidths=0.7, label="end $q_F^m$")
    ax.plot([], [], "o", color="0.35", ms=2.2, label=f"position per slot ({len(trajectories[0])} slots)")
    if len(devices) <= 40:
        for d in devices:
            ax.annotate(str(d["id"]), point(d["position_m"], f"device {d.get('id')} position_m"), xytext=(4, 4),
                        textcoords="offset points", fontsize=6, color="0.3", zorder=5)
    ax.scatter([gateway[0]], [gateway[1]], s=150, marker="^", color="black", zorder=6, label="gateway (GW)")
    ax.annotate("GW", gateway, xytext=(8, -4), textcoords="offset points", fontsize=10, fontweight="bold")
    ax.set_xlim(*limits)
    ax.set_ylim(*limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.set_title(f"{title}: served {served_total} / {len(devices)} by {len(uavs)} UAVs")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3, fontsize=7.5, frameon=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", help="scenario JSON (uavrelay-scenario/1)")
    ap.add_argument("plans", nargs="+", help="plan JSON (uavrelay-plan/1), one panel each")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--labels", help="comma-separated panel labels, e.g. FD,HD (default: from the plans)")
    ap.add_argument("--dpi", type=int, default=130)
    args = ap.parse_args()

    scenario = load_json(args.scenario, "scenario")
    plans = [load_json(p, "plan") for p in args.plans]
    labels = args.labels.split(",") if args.labels else [default_label(p) for p in plans]
    if len(labels) != len(plans):
        sys.exit(f"plot_plan.py: --labels: expected {len(plans)} labels, got {len(labels)}")
    slots = scenario.get("slots")
    fleet = "uavs" in scenario or any("uavs" in plan for plan in plans)
    if fleet:
        return main_fleet(args, scenario, plans, labels)
    for path, plan in zip(args.plans, plans):
        if len(plan.get("trajectory_m", [])) != slots:
            sys.exit(f"plot_plan.py: {path}: trajectory_m has {len(plan.get('trajectory_m', []))} points, "
                     f"the scenario has {slots} slots")

    pts = [point(scenario["gateway_m"], "gateway_m"), point(scenario["uav"]["start_m"], "uav.start_m"),
           point(scenario["uav"]["end_m"], "uav.end_m")]
    pts += [point(d["position_m"], "position_m") for d in scenario["devices"]]
    for plan in plans:
        pts += [point(q, "trajectory_m") for q in plan["trajectory_m"]]
    limits = square_limits(pts)

    n = len(plans)
    fig, axes = plt.subplots(1, n, figsize=(6.0 * n, 6.3), squeeze=False)
    for i, (plan, label) in enumerate(zip(plans, labels)):
        draw(axes[0][i], scenario, plan, panel_label(i, n, label), limits)
    fig.suptitle(f"scenario {scenario.get('name', args.scenario)}: K = {len(scenario['devices'])}, "
                 f"N = {slots}, slot {scenario.get('slot_s')} s", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95))  # room for the suptitle above the panel titles
    fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    print(f"wrote {args.output}")


def main_fleet(args, scenario, plans, labels):
    slots = scenario.get("slots")
    uavs = fleet_uavs(scenario)
    pts = [point(scenario["gateway_m"], "gateway_m")] + [p for _, start, end in uavs for p in (start, end)]
    pts += [point(d["position_m"], "position_m") for d in scenario["devices"]]
    for path, plan in zip(args.plans, plans):
        for m, traj in enumerate(fleet_trajectories(plan, uavs, path)[0]):
            if len(traj) != slots:
                sys.exit(f"plot_plan.py: {path}: UAV {uavs[m][0]} has {len(traj)} points, the scenario has {slots} slots")
            pts += traj
    limits = square_limits(pts)
    n = len(plans)
    fig, axes = plt.subplots(1, n, figsize=(6.0 * n, 6.6), squeeze=False)
    for i, (path, plan, label) in enumerate(zip(args.plans, plans, labels)):
        draw_fleet(axes[0][i], scenario, plan, panel_label(i, n, label), limits, path)
    fig.suptitle(f"scenario {scenario.get('name', args.scenario)}: K = {len(scenario['devices'])}, "
                 f"M = {len(uavs)}, N = {slots}, slot {scenario.get('slot_s')} s", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
