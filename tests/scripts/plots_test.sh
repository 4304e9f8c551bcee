#!/usr/bin/env bash
# The plot scripts draw their figures from real deburr output.
set -euo pipefail
deburr="$1"
root="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$deburr" simulate --case case2 --table1 3 --trace "$work/t.csv" --surface "$work/s.csv" >/dev/null
/usr/bin/python3 "$root/scripts/plot_pass.py" --trace "$work/t.csv" --surface "$work/s.csv" \
  --title test --out "$work/pass"
"$deburr" train --db "$work/r.db" --generations 3 --quiet >/dev/null
"$deburr" refine 1 --db "$work/r.db" --max-evals 20 >/dev/null
/usr/bin/python3 "$root/scripts/plot_convergence.py" --db "$work/r.db" --run 1 --out "$work/conv"
for png in pass-surface pass-signals conv-generations conv-evaluations; do
  file="$work/$png.png"
  [ -s "$file" ] || { echo "missing $png.png"; exit 1; }
  head -c 8 "$file" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "$png.png is not a PNG"; exit 1; }
done
echo "plots: 4 figures drawn"
