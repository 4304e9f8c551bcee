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
# A bests file as scripts/reproduce_paper.py writes it, from refinements of a
# line run (1) and a paper run (2).
"$deburr" train --db "$work/r.db" --generations 1 --set objective=paper --quiet >/dev/null
echo "objective,case,optimizer,seed,score,count,removed_frac,max_burr_left,max_gouge" > "$work/bests.csv"
for run in 1 2; do
  "$deburr" refine $run --db "$work/r.db" --max-evals 5 --json --algorithm LN_SBPLX \
    | /usr/bin/python3 -c "import json, sys; r = json.load(sys.stdin); c = r['results'][0]
print(f\"{r['objective']},case1,LN_SBPLX,1,{r['best_fitness']},{c['count']},{c['removed_frac']},{c['max_burr_left']},{c['max_gouge']}\")" \
    >> "$work/bests.csv"
done
/usr/bin/python3 "$root/scripts/plot_score_vs_removed.py" --csv "$work/bests.csv" --out "$work/scatter"
for png in pass-surface pass-signals conv-generations conv-evaluations scatter; do
  file="$work/$png.png"
  [ -s "$file" ] || { echo "missing $png.png"; exit 1; }
  head -c 8 "$file" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "$png.png is not a PNG"; exit 1; }
done
echo "plots: 5 figures drawn"
