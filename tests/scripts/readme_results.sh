#!/usr/bin/env bash
# The README's results tables are the output of the README's main job:
# this runs its two experiments into a fresh store and compares the report's
# tables with the README block between the "results:begin" and
# "results:end" markers. With --write it replaces the block instead, so the
# tables are regenerated, never edited by hand.
#   bash tests/scripts/readme_results.sh AGVSIM README.md [--write]
set -euo pipefail
agvsim=$(realpath "$1")
readme=$(realpath "$2")
mode=${3:-check}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cd "$scratch"

"$agvsim" experiment --db results.sqlite > experiment.txt 2> experiment.err
"$agvsim" experiment --orders-per-seed 120,1 --policies shortest,dstar-lite,reserve,eco --db results.sqlite \
  > shifts.txt 2> shifts.err
{
  "$agvsim" report --db results.sqlite --section policy_comparison --format markdown \
    --columns policy,scenario,runs,tasks,energy_kj,energy_ci95_kj,makespan_s,energy_per_lb,energy_per_tight_lb,unfinished,orders_per_hour,orders_per_hour_ci95
  # On the fixed tasks every pair is one outcome: the first table says it all.
  "$agvsim" report --db results.sqlite --section paired_comparison --format markdown \
    --scenario paper/orders-per-seed:120:1 \
    --columns scenario,policy_a,policy_b,pairs,energy_diff_kj,energy_diff_ci95_kj,energy_diff_outcomes
} | sed -E 's/^## (.*)$/**\1**/' > tables.md

if ! grep -q '<!-- results:begin' "$readme" || ! grep -q '<!-- results:end' "$readme"; then
  echo "readme_results: $readme has no results:begin / results:end markers" >&2
  exit 1
fi
sed -n '/<!-- results:begin/,/<!-- results:end/p' "$readme" | sed '1d;$d' > readme_block.md
if [[ $mode == --write ]]; then
  awk -v tables="$scratch/tables.md" '
    /<!-- results:begin/ { print; while ((getline line < tables) > 0) print line; skip = 1; next }
    /<!-- results:end/ { skip = 0 }
    !skip { print }' "$readme" > readme.new
  cp readme.new "$readme"
  echo "readme_results: wrote the tables into $readme"
  exit 0
fi
if ! diff -u readme_block.md tables.md; then
  echo "readme_results: the README's results tables are stale; regenerate them with:" >&2
  echo "  bash tests/scripts/readme_results.sh $1 $2 --write" >&2
  exit 1
fi
echo "readme_results: the README's tables match the main job's report"
