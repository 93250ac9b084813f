#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (preset "fuzz", build/fuzz) and runs
# each for SECONDS (default 60), starting from the seeds in fuzz/corpus/<target>/.
# Exits 1 when any target crashed, leaked, timed out or ran out of memory; the
# input that did it is build/fuzz/artifacts/<target>/crash-* (or leak-, timeout-, oom-).
# Usage: fuzz/run.sh [SECONDS] [TARGET...]   (targets: layout_csv tasks stock movingai_map movingai_scen model_file model_payload sweep_file)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(layout_csv tasks stock movingai_map movingai_scen model_file model_payload sweep_file)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target agvsim_fuzz_targets

failed=()
for target in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$target      # grows while fuzzing; the seeds in git stay as they are
  artifacts=build/fuzz/artifacts/$target
  mkdir -p "$corpus" "$artifacts"
  echo "== $target: ${seconds} s"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb also bounds a single allocation
  # (512 MiB: far above what any valid input here needs, low enough that a count used for
  # allocation before it is checked - issue 18's 10 KB model taking 5.4 GB - is a finding).
  if ! "build/fuzz/fuzz/${target}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=512 -malloc_limit_mb=512 \
       -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "fuzz/corpus/$target" \
       >"build/fuzz/$target.log" 2>&1; then
    failed+=("$target")
    tail -n 40 "build/fuzz/$target.log"
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "build/fuzz/$target.log" || true
done

if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]} (inputs under build/fuzz/artifacts/)" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets ran ${seconds} s each without a crash"
