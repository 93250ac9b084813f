#!/usr/bin/env bash
# The benchmark anchors (bench/RESULTS.md, Anchors): agvsim against SimPy on
# the paper warehouse's 8-hour shift (per shift and per move, only where both
# made the same moves), and against PyTorch on one full MADDPG update, both
# sides in one run so the ratios share the machine's state.
#
#   bash bench/run_anchors.sh             # anchors, default flags
#   AGVSIM_NATIVE=ON bash bench/run_anchors.sh   # the same with -march=native
#   bash bench/run_anchors.sh --scaling   # also the 10 .. 1,000 AGV series (ANCHOR_FLEETS):
#                                         # bench/scaling.csv and bench/scaling.svg
#
# Benchmarks never run in CI, so their Python packages are installed here,
# not in .ci/install-deps. Builds in build/anchors (build/anchors-native).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
native="${AGVSIM_NATIVE:-OFF}"
build="$repo/build/anchors"
[[ "$native" == "ON" ]] && build="$repo/build/anchors-native"
scaling=0
[[ "${1:-}" == "--scaling" ]] && scaling=1
# Debian's python3-simpy3 / python3-torch live in the system interpreter, not in a pyenv one.
python=/usr/bin/python3
repeats="${ANCHOR_REPEATS:-5}"

# --- packages: only what is missing. libopenblas0-pthread is libtorch's own
# recommendation; without it torch falls back to the reference BLAS, ~20x slower.
missing=()
for package in python3-simpy3 python3-torch libopenblas0-pthread; do
  dpkg -s "$package" >/dev/null 2>&1 || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "installing ${missing[*]}" >&2
  sudo_cmd=()
  [[ "$(id -u)" != 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}" >&2
fi

# --- C++ benches, Release.
targets=(anchors_bench learning_bench)
((scaling)) && targets+=(scaling_chart)
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DAGVSIM_BUILD_BENCH=ON \
  -DAGVSIM_NATIVE="$native" >/dev/null
cmake --build "$build" -j2 --target "${targets[@]}" >&2

# One thread everywhere: agvsim's learner is single-threaded (Eigen without OpenMP).
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
results="$(mktemp -d)"
trap 'rm -rf "$results"' EXIT

# Alternated runs (SimPy, shortest, dstar-lite, SimPy, ...): a drift of the
# shared machine's speed then touches every side alike. shift_ratios.py
# prints a ratio only where both sides did the same work (moves, metres,
# orders done), since the SimPy model follows shortest's rules.
echo "== shift: SimPy, agvsim shortest, agvsim dstar-lite, alternated $repeats times" >&2
for ((run = 0; run < repeats; run++)); do
  "$python" "$repo/bench/anchors/simpy_shift.py" | tee -a "$results/simpy.jsonl" >&2
  "$build/bench/anchors_bench" paper --policy shortest | tee -a "$results/agvsim_shortest.jsonl" >&2
  "$build/bench/anchors_bench" paper --policy dstar-lite | tee -a "$results/agvsim_dstar.jsonl" >&2
done

echo "== full MADDPG update: agvsim (learning_bench), then PyTorch" >&2
"$build/bench/learning_bench" \
  --benchmark_filter='BM_MaddpgFullUpdate30Agents(LargeStore)?/1024' \
  --benchmark_repetitions="$repeats" --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$results/learning.json"
"$python" "$repo/bench/anchors/torch_maddpg.py" --repeats "$repeats" --agent-stride 30 \
  | tee "$results/torch_small.json" >&2
"$python" "$repo/bench/anchors/torch_maddpg.py" --repeats "$repeats" --agent-stride 2 \
  | tee "$results/torch_large.json" >&2

printf '\nAGVSIM_NATIVE=%s\n' "$native"
"$python" "$repo/bench/anchors/shift_ratios.py" "$results"
"$python" - "$results" <<'EOF'
import json, sys, os
d = sys.argv[1]
load = lambda name: json.load(open(os.path.join(d, name)))
learning = load("learning.json")["benchmarks"]
def median(name, field):
    row = next(b for b in learning if b["name"] == f"{name}/1024_median")
    assert row["time_unit"] == "ms"
    return row[field]
print("full MADDPG update (30 agents, batch 1024), ms, median")
for stride, name, torch_file in ((30, "BM_MaddpgFullUpdate30Agents", "torch_small.json"),
                                 (2, "BM_MaddpgFullUpdate30AgentsLargeStore", "torch_large.json")):
    t = load(torch_file)
    ours_real, ours_cpu = median(name, "real_time"), median(name, "cpu_time")
    print(f"  store stride {stride:>2}: agvsim {ours_real:.1f} (cpu {ours_cpu:.1f}); "
          f"PyTorch plain {t['ms_per_full_update_plain']:.1f} (cpu {t['cpu_ms_per_full_update_plain']:.1f}), "
          f"shared first layer {t['ms_per_full_update_shared_first_layer']:.1f} "
          f"(cpu {t['cpu_ms_per_full_update_shared_first_layer']:.1f})")
    print(f"    ratio PyTorch / agvsim (cpu): plain x{t['cpu_ms_per_full_update_plain'] / ours_cpu:.2f}, "
          f"shared first layer x{t['cpu_ms_per_full_update_shared_first_layer'] / ours_cpu:.2f}")
EOF

((scaling)) || exit 0

# --- scaling: one shift per fleet size, each under /usr/bin/time -v for its peak memory.
echo "== scaling on grid_warehouse_for_fleet(n)" >&2
csv="$repo/bench/scaling.csv"
echo "agvs,nodes,orders,orders_done,events,wall_s,cpu_s,peak_rss_mb,gridlocks,sim_end_h" >"$csv"
# 400 and 600 bound where grid_warehouse_for_fleet stops carrying its shift (RESULTS.md).
for n in ${ANCHOR_FLEETS:-10 30 100 300 400 600 1000}; do
  /usr/bin/time -v "$build/bench/anchors_bench" grid --agvs "$n" >"$results/grid.json" 2>"$results/time.txt"
  cat "$results/grid.json" >&2
  "$python" - "$results/grid.json" "$results/time.txt" >>"$csv" <<'EOF'
import json, re, sys
r = json.load(open(sys.argv[1]))
rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1))
print(f"{r['agvs']},{r['nodes']},{r['orders']},{r['orders_done']},{r['events']},{r['wall_s']:.3f},"
      f"{r['cpu_s']:.3f},{rss_kb / 1024:.1f},{r['gridlocks']},{r['sim_end_h']:.3f}")
EOF
done
"$build/bench/scaling_chart" "$csv" "$repo/bench/scaling.svg"
cat "$csv"
"$python" "$repo/bench/anchors/scaling_summary.py" "$csv"
