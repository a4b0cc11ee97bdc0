#!/usr/bin/env bash
# The main job (`make run`): solve the built-in default scenario in FD and HD, evaluate both
# plans, print their summaries side by side, and draw the two trajectories in one picture.
#
#   bash scripts/run-default.sh CLI OUTDIR        e.g.  bash scripts/run-default.sh build/uavrelay out
#
# Writes to OUTDIR: default-scenario.json, default-{fd,hd}.plan.json,
# default-{fd,hd}.iterations.csv, default-{fd,hd}.solve.txt (the solve summaries),
# default-{fd,hd}.evaluation.json, default-{fd,hd}.html (the missions to play in a browser,
# docs/VIEW.md), default-summary.txt and default-trajectories.png. Exits non-zero as soon as
# any step fails.
# PYTHON (default /usr/bin/python3) must have matplotlib.
set -euo pipefail

if [ "$#" -ne 2 ]; then
  echo "usage: bash scripts/run-default.sh CLI OUTDIR" >&2
  exit 64
fi
cli=$1
out=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
python=${PYTHON:-/usr/bin/python3}

step() { printf '==> %s\n' "$*" >&2; }
fail() { printf 'run-default.sh: error: %s\n' "$*" >&2; exit 1; }

[ -x "$cli" ] || fail "$cli: not an executable (build first: make build)"
command -v "$python" > /dev/null 2>&1 || fail "$python: not found (set PYTHON=... to a python3 with matplotlib)"
"$python" -c 'import matplotlib' 2> /dev/null ||
  fail "$python has no matplotlib (apt-get install python3-matplotlib, or set PYTHON=...)"
mkdir -p "$out"

scenario=$out/default-scenario.json
step "generate the default scenario (preset fig3, seed 1) -> $scenario"
"$cli" generate --preset fig3 --seed 1 -o "$scenario"

for duplex in fd hd; do
  plan=$out/default-$duplex.plan.json
  step "solve ${duplex^^} -> $plan (progress below)"
  t0=$(date +%s.%N)
  if ! "$cli" solve "$scenario" --duplex "$duplex" -o "$plan" --log "$out/default-$duplex.iterations.csv" \
      > "$out/default-$duplex.solve.txt"; then
    cat "$out/default-$duplex.solve.txt" >&2
    fail "solve --duplex $duplex failed"
  fi
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v d="${duplex^^}" 'BEGIN { printf "    %s solved in %.1f s wall\n", d, b - a }' >&2
  step "evaluate ${duplex^^} plan"
  if ! "$cli" evaluate --json "$scenario" "$plan" > "$out/default-$duplex.evaluation.json"; then
    "$cli" evaluate "$scenario" "$plan" >&2 || true
    fail "the ${duplex^^} plan did not pass the evaluator"
  fi
done

step "summary"
"$python" - "$scenario" "$out/default-fd.plan.json" "$out/default-fd.evaluation.json" \
  "$out/default-hd.plan.json" "$out/default-hd.evaluation.json" <<'EOF' | tee "$out/default-summary.txt"
import json, sys
scenario = json.load(open(sys.argv[1]))
k = len(scenario["devices"])
cols = []
for plan_path, eval_path in ((sys.argv[2], sys.argv[3]), (sys.argv[4], sys.argv[5])):
    plan, ev = json.load(open(plan_path)), json.load(open(eval_path))
    prov, summ = plan.get("provenance", {}), plan.get("summary", {})
    cols.append([
        f"{ev['served']} / {k}",
        f"{ev['served_throughput_mbit']:.2f}",
        f"{ev['total_throughput_mbit']:.2f}",
        f"{ev['max_cache_mbit']:.1f} / {scenario['uav']['cache_mbit']:g}",
        "valid" if ev["valid"] else "INVALID",
        str(prov.get("status", "?")),
        f"{prov.get('sca_iterations', '?')} ({prov.get('subproblem_iterations', prov.get('ipopt_iterations', '?'))} subproblem)",
        f"{summ['solve_s']:.1f}" if "solve_s" in summ else "?",
    ])
rows = ["served / K", "served throughput (Mbit)", "total throughput (Mbit)", "max cache (Mbit)",
        "evaluation", "status", "SCA iterations", "solve time (s)"]
print(f"scenario {scenario['name']}: K = {k}, N = {scenario['slots']}, slot {scenario['slot_s']} s")
w0 = max(map(len, rows))
w = max(12, max(len(c) for col in cols for c in col))
print(f"{'':<{w0}}  {'FD':>{w}}  {'HD':>{w}}")
for i, r in enumerate(rows):
    print(f"{r:<{w0}}  {cols[0][i]:>{w}}  {cols[1][i]:>{w}}")
print("why HD serves " + cols[1][0].split()[0] + " where the paper has 13: the paper's schedule (penalty from the first "
      "iteration, --set relaxation_iterations=0) serves 17 on this drop; relaxing first serves all 20, proven optimal "
      "by the upper bound (docs/RESULTS.md, Fig. 3)")
EOF

for duplex in fd hd; do
  step "view ${duplex^^} -> $out/default-$duplex.html (open it in a browser)"
  "$cli" view "$scenario" "$out/default-$duplex.plan.json" -o "$out/default-$duplex.html" > /dev/null
done

png=$out/default-trajectories.png
step "draw $png"
"$python" "$here/plot_plan.py" "$scenario" "$out/default-fd.plan.json" "$out/default-hd.plan.json" \
  --labels FD,HD -o "$png" > /dev/null
step "done: plans, evaluations, iteration logs and $png in $out/"
