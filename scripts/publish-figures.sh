#!/bin/bash
# Copies finished sweeps into the docs: for every SWEEPS/figN that has a results.csv,
#   docs/results/figN.csv      the raw rows (one per run; the table RESULTS.md rests on)
#   docs/results/figN.md       mean ± 95 % CI (n) per point, the bound, the runs by status
#   docs/figures/figN.png      the plot (uavrelay plot)
# and then docs/results/claims.md (scripts/paper_claims.py over docs/results) and the tables
# inside docs/RESULTS.md (scripts/embed_tables.py).
#   bash scripts/publish-figures.sh SWEEPS [FIGURE ...]     (default: every figN in SWEEPS)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
sweeps=${1:?usage: publish-figures.sh SWEEPS [FIGURE ...]}
shift
figures=("$@")
if [ ${#figures[@]} -eq 0 ]; then
  for d in "$sweeps"/fig*; do [ -f "$d/results.csv" ] && figures+=("$(basename "$d")"); done
fi
for f in "${figures[@]}"; do
  dir="$sweeps/$f"
  [ -f "$dir/results.csv" ] || { echo "publish-figures.sh: $dir/results.csv not found" >&2; exit 2; }
  /usr/bin/python3 "$here/scripts/plot_sweep.py" "$dir" --out "$here/docs/figures" > /dev/null
  cp "$dir/results.csv" "$here/docs/results/$f.csv.tmp" && mv "$here/docs/results/$f.csv.tmp" "$here/docs/results/$f.csv"
  cp "$dir/figures/$f.md" "$here/docs/results/$f.md"
  echo "$f: $(($(wc -l < "$dir/results.csv") - 1)) runs"
done
/usr/bin/python3 "$here/scripts/paper_claims.py" --results "$here/docs/results" --out "$here/docs/results/claims.md"
echo "wrote docs/results/claims.md"
/usr/bin/python3 "$here/scripts/embed_tables.py" "$here/docs/RESULTS.md" "$here/docs/results"
