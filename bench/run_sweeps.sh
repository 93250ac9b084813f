#!/usr/bin/env bash
# Sweep speed-up and merge time (issue 8), measured in one go on this machine:
#   the 16-job sweep bench/sweep16.csv at 1 and 2 local workers and at
#   mpirun -np 1 and -np 2 (when the build has MPI), each checked to give the
#   same tables; then merging 1,000 one-run shards (the merge step of a
#   1,000-job sweep) and merging a 1,000-run store into another store.
# Usage: bash bench/run_sweeps.sh [BUILD_DIR]   (default build/release; built if missing)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=${1:-$root/build/release}
if [[ ! -x $build/cli/agvsim ]]; then
  cmake --preset release -S "$root" >/dev/null
  cmake --build --preset release --target agvsim
fi
agvsim=$build/cli/agvsim
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpi_flags=(--oversubscribe)
[[ $(id -u) -eq 0 ]] && mpi_flags+=(--allow-run-as-root)

# Wall time of a command, in seconds, its output kept in $work/last.log.
wall() {
  local start end
  start=$(date +%s.%N)
  "$@" >"$work/last.log" 2>&1 || { cat "$work/last.log"; return 1; }
  end=$(date +%s.%N)
  echo "$end - $start" | bc
}
# The tables without their wall-clock columns, as tests/support/store_tables.hpp compares them.
digest() {
  sqlite3 "$1" "SELECT run_id, policy, seed, status, total_energy_j, makespan_s, tasks_completed, events
                FROM runs ORDER BY run_id;
                SELECT run_id, task_index, agv, complete_s, energy_j FROM tasks ORDER BY run_id, task_index;
                SELECT job, status, error FROM sweep_jobs ORDER BY rowid;
                SELECT run, episode, reward, energy_j FROM training_episodes ORDER BY run, episode;" | sha256sum
}

echo "== 16-job sweep ($(grep -c . "$here/sweep16.csv") lines incl. header), $(nproc) cores"
declare -A seconds
seconds[local1]=$(wall "$agvsim" sweep "$here/sweep16.csv" --db "$work/local1.sqlite" --jobs 1)
seconds[local2]=$(wall "$agvsim" sweep "$here/sweep16.csv" --db "$work/local2.sqlite" --jobs 2)
runs=(local1 local2)
if command -v mpirun >/dev/null && "$agvsim" --version >/dev/null; then
  for np in 1 2; do
    if seconds[mpi$np]=$(wall mpirun "${mpi_flags[@]}" -np $np "$agvsim" sweep "$here/sweep16.csv" \
                          --db "$work/mpi$np.sqlite"); then
      runs+=(mpi$np)
    else
      echo "mpirun -np $np failed (agvsim built without MPI?)"
    fi
  done
fi
reference=$(digest "$work/local1.sqlite")
printf '%-22s %8s %8s  %s\n' "how" "wall s" "speed-up" "same tables as --jobs 1"
for r in "${runs[@]}"; do
  same=no
  [[ $(digest "$work/$r.sqlite") == "$reference" ]] && same=yes
  printf '%-22s %8.2f %8.2f  %s\n' "$r" "${seconds[$r]}" "$(echo "${seconds[local1]} / ${seconds[$r]}" | bc -l)" "$same"
done

echo "== merge of 1,000 runs"
{
  echo "job,layout,tasks,policy,seed"
  for s in $(seq 1 1000); do echo "s$s,$root/data/paper,$root/data/paper/tasks.csv,shortest,$s"; done
} >"$work/sweep1000.csv"
wall "$agvsim" sweep "$work/sweep1000.csv" --db "$work/big.sqlite" --jobs 2 >/dev/null
grep "runs merged" "$work/last.log" | sed 's/^/1,000 one-run shards (merge step of the sweep): /'
merge_s=$(wall "$agvsim" merge "$work/copy.sqlite" "$work/big.sqlite")
echo "one store of 1,000 runs into an empty store (agvsim merge, wall incl. start-up): $merge_s s"
merge_s=$(wall "$agvsim" merge "$work/copy.sqlite" "$work/big.sqlite")
echo "the same store again into the store holding 1,000 runs: $merge_s s"
sqlite3 "$work/copy.sqlite" "SELECT 'runs in the second store: ' || count(*) || ', distinct ids: ' || count(DISTINCT run_id) FROM runs"
