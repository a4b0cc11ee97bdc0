#!/usr/bin/env bash
# `make bench`: the Google Benchmark programs (evaluator, simulator, floor), then a solve-time table.
#
#   bash scripts/bench.sh BUILD_DIR          e.g.  bash scripts/bench.sh build
#
# Solve-time table: for each size (K, N), duplex, method, objective and subproblem backend,
# solve R random paper-default scenarios (seeds 1..R) with `uavrelay solve --quiet --log` and
# report the MEDIAN over seeds of the CPU seconds (user + system, from /usr/bin/time), the wall
# seconds, SCA iterations and subproblem iterations (Newton steps of the interior-point method,
# Ipopt iterations of Ipopt), the median and largest Newton steps of one subproblem (over every
# subproblem of the row's runs, from the --log history), the mean served count, the median upper
# bound and the statuses; and, where both backends ran on the same scenarios, the median over
# seeds of the CPU-time ratio ipopt / ipm, each pair measured back to back in the same run.
# With BENCH_BASE (another build's uavrelay, e.g. the previous main) every solve also runs with
# it, right after the current one on the same scenario, as rows of build "base".
#
# The scale rows (issue "scale"; on by default, BENCH_SCALE=0 skips them) are larger drops with
# a wider area and a larger cache, written KxN@AREA/C: K 100, N 300 in 800 m and K 200, N 700 in
# 1,200 m with C 3,000 Mbit; BENCH_K500=1 adds K 500, N 1,000 in 2,000 m with C 5,000 Mbit
# (tens of minutes). Sizes above BENCH_HD_MAX_K devices run FD only. The table is printed and written
# to BUILD_DIR/bench/solve-table.md; every run's scenario, plan, log and summary are kept in
# BUILD_DIR/bench/solve-runs/.
#
# Environment (defaults in brackets):
#   BENCH_SEEDS       R, seeds per row                                  [3]
#   BENCH_SIZES       sizes as KxN, KxN@AREA or KxN@AREA/C              [10x40 20x70 40x100 60x160]
#   BENCH_SCALE       0 skips the scale rows 100x300@800 200x700@1200/3000  [1]
#   BENCH_K500        1 adds the scale row 500x1000@2000/5000               [0]
#   BENCH_HD_MAX_K    sizes with K above this run FD only                [100]
#   BENCH_BASE        a second uavrelay to run beside each solve         []
#   BENCH_DUPLEX      duplex modes                                      [fd hd]
#   BENCH_METHODS     any of: sca fixed-trajectory fixed-resources      [sca]
#   BENCH_OBJECTIVES  any of: max-served max-throughput                 [max-served]
#   BENCH_BACKENDS    subproblem backends, any of: ipm ipopt            [ipm ipopt]
#   BENCH_IPOPT_MAX_K sizes with K above this run the ipm backend only  [40]
#                     (Ipopt needs ~700 s per solve at K 60, hours at K 100)
#   BENCH_SET         extra --set NAME=VALUE words for every solve      []
#   BENCH_MICRO       0 skips the Google Benchmark programs             [1]
#   BENCH_TIME_LIMIT  --time-limit of each solve in seconds, 0 = none   [0]
#   PYTHON            python3 for the medians (stdlib only)             [/usr/bin/python3]
#
# The windows of paper-default (s_k in [2, 15], e_k in [25, 50] for N = 70) are scaled to N:
# start_max = round(15 N / 70), end_min = round(25 N / 70), end_max = round(50 N / 70).
# Exit status: non-zero when a benchmark program fails or any solve fails (the table is still
# written, with the failures counted).
set -euo pipefail

build=${1:-build}
cli=$build/uavrelay
benchdir=$build/bench
runs=$benchdir/solve-runs
seeds=${BENCH_SEEDS:-3}
sizes=${BENCH_SIZES:-10x40 20x70 40x100 60x160}
[ "${BENCH_SCALE:-1}" = 0 ] || sizes="$sizes 100x300@800 200x700@1200/3000"
[ "${BENCH_K500:-0}" = 0 ] || sizes="$sizes 500x1000@2000/5000"
hd_max_k=${BENCH_HD_MAX_K:-100}
base_cli=${BENCH_BASE:-}
builds=current
[ -z "$base_cli" ] || builds="current base"
duplexes=${BENCH_DUPLEX:-fd hd}
methods=${BENCH_METHODS:-sca}
objectives=${BENCH_OBJECTIVES:-max-served}
backends=${BENCH_BACKENDS:-ipm ipopt}
ipopt_max_k=${BENCH_IPOPT_MAX_K:-40}
extra_set=${BENCH_SET:-}
micro=${BENCH_MICRO:-1}
time_limit=${BENCH_TIME_LIMIT:-0}
python=${PYTHON:-/usr/bin/python3}
command -v "$python" > /dev/null 2>&1 || python=python3

fail() { printf 'bench.sh: error: %s\n' "$*" >&2; exit 1; }
[ -x "$cli" ] || fail "$cli: not an executable (build first: make build)"
[ -z "$base_cli" ] || [ -x "$base_cli" ] || fail "BENCH_BASE: $base_cli is not an executable"
case $seeds in '' | *[!0-9]* | 0) fail "BENCH_SEEDS: expected a whole number >= 1, got \"$seeds\"" ;; esac
for size in $sizes; do
  case $size in
    *[!0-9x@/.]* | *x*x* | *@*@* | */*/*) fail "BENCH_SIZES: expected KxN, KxN@AREA or KxN@AREA/C, got \"$size\"" ;;
    [0-9]*x[0-9]* | [0-9]*x[0-9]*@[0-9]* | [0-9]*x[0-9]*@[0-9]*/[0-9]*) ;;
    *) fail "BENCH_SIZES: expected KxN, KxN@AREA or KxN@AREA/C, got \"$size\"" ;;
  esac
done
case $time_limit in '' | *[!0-9.]*) fail "BENCH_TIME_LIMIT: expected seconds, got \"$time_limit\"" ;; esac
mkdir -p "$runs"
status=0

# ---- Google Benchmark programs ----
if [ "$micro" != 0 ]; then
  for prog in bench_evaluate bench_simulate bench_floor; do
    exe=$benchdir/$prog
    if [ ! -x "$exe" ]; then
      printf '==> %s: not built (Google Benchmark not found at configure time?), skipped\n' "$exe" >&2
      continue
    fi
    printf '==> %s\n' "$exe" >&2
    if ! "$exe" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_out="$benchdir/$prog.json" --benchmark_out_format=json; then
      printf 'bench.sh: %s failed\n' "$exe" >&2
      status=1
    fi
  done
fi

# ---- Medians (also on an interrupt, from the runs done so far) ----
write_table() {
  "$python" - "$results" "$seeds" "$(nproc 2> /dev/null || echo '?')" "$time_limit" <<'EOF' | tee "$benchdir/solve-table.md"
import csv, os, statistics, sys, time
path, seeds, cores, limit = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
rows = list(csv.DictReader(open(path), delimiter="\t"))
groups = {}
for r in rows:
    groups.setdefault((int(r["K"]), int(r["N"]), r["duplex"], r["method"], r["objective"], r["backend"], r["area"],
                       r["build"]), []).append(r)

def subproblem_steps(rs):
    """Newton steps (Ipopt iterations) of every subproblem of these runs, from their histories."""
    steps = []
    for r in rs:
        if os.path.exists(r["log"]):
            steps += [int(h["subproblem_iterations"]) for h in csv.DictReader(open(r["log"]))]
    return steps
# CPU-time ratio ipopt / ipm per scenario (same K, N, duplex, method, objective, seed).
cpu = {}
for r in rows:
    if r["exit"] == "0" and r["cpu"]:
        cpu[(r["K"], r["N"], r["area"], r["build"], r["duplex"], r["method"], r["objective"], r["seed"], r["backend"])] = float(r["cpu"])
def speedup(key):
    ratios = []
    for r in groups[key]:
        base = (r["K"], r["N"], r["area"], r["build"], r["duplex"], r["method"], r["objective"], r["seed"])
        a, b = cpu.get(base + ("ipopt",)), cpu.get(base + ("ipm",))
        if a and b:
            ratios.append(a / b)
    return f"{statistics.median(ratios):.1f}x (n={len(ratios)})" if ratios else "-"

def med(rs, key, fmt):
    v = [float(r[key]) for r in rs if r[key] not in ("", None)]
    return fmt.format(statistics.median(v)) if v else "-"

print(f"# Solve time, paper-default scenarios, median over {seeds} seed(s)")
print()
print(f"{time.strftime('%Y-%m-%d %H:%M')}, {cores} core(s), shared machine: times are indicative. "
      "Windows scaled to N (s_k <= round(15N/70), e_k in [round(25N/70), round(50N/70)])."
      + (f" Time limit {limit:g} s per solve." if limit > 0 else ""))
print()
print("| K | N | area m (C Mbit) | build | duplex | method | objective | backend | runs | median CPU s | median wall s | median SCA it "
      "| median subproblem it | steps per subproblem median / max | mean served | median bound | statuses | ipopt / ipm CPU |")
print("|--:|--:|:--|:--|:--|:--|:--|:--|--:|--:|--:|--:|--:|--:|--:|--:|:--|--:|")
# Rows: by objective, then method (in the order asked for), then size, then duplex.
order = {}
for r in rows:
    for col in ("objective", "method", "duplex", "backend"):
        order.setdefault((col, r[col]), len(order))
for key in sorted(groups, key=lambda g: (order[("objective", g[4])], order[("method", g[3])], g[0], g[1], g[6],
                                         order[("duplex", g[2])], order[("backend", g[5])], g[7] != "current")):
    rs = groups[key]
    ok = [r for r in rs if r["exit"] == "0"]
    served = [float(r["served"]) for r in ok if r["served"]]
    mean_served = f"{statistics.mean(served):.2f} / {key[0]}" if served else "-"
    statuses = {}
    for r in rs:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    status_text = ", ".join(f"{n} {s}" for s, n in sorted(statuses.items())) or "-"
    failed = len(rs) - len(ok)
    runs = f"{len(rs)}" + (f" ({failed} failed)" if failed else "")
    ratio = speedup(key) if key[5] == "ipm" else ""
    steps = subproblem_steps(ok)
    steps_text = f"{statistics.median(steps):g} / {max(steps)}" if steps else "-"
    print(f"| {key[0]} | {key[1]} | {key[6]} | {key[7]} | {key[2]} | {key[3]} | {key[4]} | {key[5]} | {runs} "
          f"| {med(ok, 'cpu', '{:.2f}')} | {med(ok, 'seconds', '{:.2f}')} | {med(ok, 'sca', '{:g}')} "
          f"| {med(ok, 'ipopt', '{:g}')} | {steps_text} | {mean_served} | {med(ok, 'bound', '{:g}')} | {status_text} | {ratio} |")
EOF
}

# ---- Solve-time table ----
count_words() { set -- $1; echo $#; }
total=$(( $(count_words "$sizes") * $(count_words "$duplexes") * $(count_words "$methods") *
          $(count_words "$objectives") * $(count_words "$backends") * $(count_words "$builds") * seeds ))
results=$benchdir/solve-runs.tsv
printf 'K\tN\tarea\tbuild\tduplex\tmethod\tobjective\tbackend\tseed\texit\tstatus\tserved\tK_total\tseconds\tcpu\tsca\tipopt\tbound\tlog\n' > "$results"
printf '==> solve-time table: %d solves (%s seed(s) per row)\n' "$total" "$seeds" >&2

# The value after the label of one summary line, e.g. `field "$out" served` -> "3 / 3".
field() { printf '%s\n' "$1" | awk -v key="$2" '
  { label = substr($0, 1, 22); sub(/ +$/, "", label) }
  label == key && !done { v = substr($0, 23); sub(/^ +/, "", v); print v; done = 1 }'; }

i=0
bench_start=$(date +%s)
trap 'printf "\nbench.sh: interrupted after %d of %d solves; the table of the runs so far:\n" "$i" "$total" >&2
      write_table || true; exit 130' INT TERM
for size in $sizes; do
  k=${size%%x*}
  rest=${size#*x}
  n=${rest%%@*}
  area=default; cache=""; shape_sets=""
  case $rest in *@*) area=${rest#*@}; area=${area%%/*}; shape_sets="--set area=$area" ;; esac
  case $rest in */*) cache=${rest#*/}; shape_sets="$shape_sets --set cache_mbit=$cache" ;; esac
  name_tag=K${k}-N${n}${shape_sets:+-A${area}}${cache:+-C${cache}}
  area="$area${cache:+, C $cache}"
  start_max=$(( (15 * n + 35) / 70 ))
  end_min=$(( (25 * n + 35) / 70 ))
  end_max=$(( (50 * n + 35) / 70 ))
  for seed in $(seq 1 "$seeds"); do
    scenario=$runs/${name_tag}-seed${seed}.scenario.json
    # shellcheck disable=SC2086
    "$cli" generate --preset paper-default --seed "$seed" --set K="$k" --set N="$n" $shape_sets \
      --set start_max="$start_max" --set end_min="$end_min" --set end_max="$end_max" \
      --set name="bench-${name_tag}-seed${seed}" -o "$scenario" || fail "generate $size seed $seed failed"
    for objective in $objectives; do
      for method in $methods; do
        for duplex in $duplexes; do
         for backend in $backends; do
          for build in $builds; do
          i=$((i + 1))
          tag=${name_tag}-${duplex}-${method}-${objective}-${backend}-seed${seed}
          [ "$build" = current ] || tag=$tag-$build
          exe=$cli
          [ "$build" = current ] || exe=$base_cli
          if [ "$backend" = ipopt ] && [ "$k" -gt "$ipopt_max_k" ]; then
            printf '[%d/%d] %-52s skipped (K > BENCH_IPOPT_MAX_K=%s)\n' "$i" "$total" "$tag" "$ipopt_max_k" >&2
            continue
          fi
          if [ "$duplex" = hd ] && [ "$k" -gt "$hd_max_k" ]; then
            printf '[%d/%d] %-52s skipped (K > BENCH_HD_MAX_K=%s)\n' "$i" "$total" "$tag" "$hd_max_k" >&2
            continue
          fi
          rm -f "$runs/$tag".*   # no stale files of an earlier run
          sets="--set backend=$backend"
          for kv in $extra_set; do sets="$sets --set $kv"; done
          t0=$(date +%s.%N)
          set +e
          # shellcheck disable=SC2086
          out=$(/usr/bin/time -f '%U %S' -o "$runs/$tag.time.txt" "$exe" solve "$scenario" --quiet --duplex "$duplex" \
                  --method "$method" --objective "$objective" $sets \
                  --time-limit "$time_limit" -o "$runs/$tag.plan.json" --log "$runs/$tag.iterations.csv" 2> "$runs/$tag.stderr.txt")
          code=$?
          set -e
          t1=$(date +%s.%N)
          cpu=$(awk 'NR == 1 && NF == 2 { printf "%.3f", $1 + $2 }' "$runs/$tag.time.txt" 2> /dev/null || true)
          printf '%s\n' "$out" > "$runs/$tag.summary.txt"
          st=$(field "$out" status); st=${st:-no-summary}
          served=$(field "$out" served)                  # "a / b"
          served_a=${served%% /*}; served_b=${served##*/ }
          iters=$(field "$out" iterations)               # "N SCA, M Ipopt"
          sca=$(printf '%s\n' "$iters" | awk '{ print $1 }')
          ipopt=$(printf '%s\n' "$iters" | awk '{ print $3 }')
          secs=$(field "$out" time); secs=${secs%% s}    # "X s"
          bound=$(field "$out" "upper bound"); bound=${bound%% *}  # "B (gap G; ...)"
          [ "$code" -eq 0 ] || status=1
          printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$k" "$n" "$area" \
            "$build" "$duplex" "$method" "$objective" "$backend" "$seed" "$code" "$st" "${served_a:-}" "${served_b:-$k}" \
            "${secs:-}" "${cpu:-}" "${sca:-}" "${ipopt:-}" "${bound:-}" "$runs/$tag.iterations.csv" >> "$results"
          awk -v i="$i" -v t="$total" -v tag="$tag" -v a="$t0" -v b="$t1" -v st="$st" -v sv="${served:-?}" \
              -v code="$code" -v cpu="${cpu:-?}" -v since="$(( $(date +%s) - bench_start ))" 'BEGIN {
            printf "[%d/%d] %-52s %7.1f s (cpu %s)  served %-9s %s%s  (%d s so far)\n", i, t, tag, b - a, cpu, sv, st,
                   code == 0 ? "" : "  EXIT " code, since }' >&2
          done
         done
        done
      done
    done
  done
done

write_table
printf '==> table written to %s (every run in %s)\n' "$benchdir/solve-table.md" "$runs" >&2
exit "$status"
