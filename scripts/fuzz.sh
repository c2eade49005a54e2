#!/usr/bin/env bash
# Builds pumpsim's libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) and runs each for a
# set time, seeded from data/. Not part of the test suite (see docs/reliability.md).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]      default: 300 s each, all targets
#   targets: measurements mixes circuit number corrected_model checkpoint
#
# The corpus grows in build-fuzz/corpus/<target>/ (kept between runs). A crash, leak, sanitizer
# report or broken property stops that target and leaves the input in build-fuzz/crashes/<target>/;
# the script then exits non-zero. Add such an input to tests/core/test_fuzz_regressions.cpp.
# Runs with `nice -n 19` and one job per target, so the machine stays usable.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-300}
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(measurements mixes circuit number corrected_model checkpoint); fi
build=${PUMPSIM_FUZZ_BUILD:-build-fuzz}

PUMPSIM_FUZZ=1 ./scripts/setup.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DPUMPSIM_FUZZ=ON -DPUMPSIM_BUILD_TESTS=OFF >/dev/null
nice -n 19 cmake --build "$build" -j2 --target pumpsim_fuzzers

# Seeds: the bundled tables each target reads, plus a few number spellings.
seed() {  # seed TARGET FILES...
  local dir="$build/corpus/$1"
  shift
  mkdir -p "$dir"
  for f in "$@"; do cp -n "$f" "$dir/seed_$(basename "$f")"; done
}
seed measurements data/pumping_test.csv
seed mixes data/mixes.csv
seed circuit data/circuits/*.csv
# A corrected model as diagnose writes it, and one naming itself; a small engine state and a manifest.
mkdir -p "$build/corpus/corrected_model" "$build/corpus/checkpoint"
printf '%s' '{"pumpsim_corrected_model": 1, "base_model": "kaplan", "base_options": {}, "effects": [{"kind": "yield_wall_stress", "parameters": {"c": 28.1}}]}' \
  >"$build/corpus/corrected_model/seed_wall"
printf '%s' '{"pumpsim_corrected_model": 1, "base_model": "/tmp/pumpsim_fuzz_model.json", "effects": []}' \
  >"$build/corpus/corrected_model/seed_other"
[[ -f "$build/corpus/checkpoint/seed_state" ]] ||
  PUMPSIM_FUZZ_SEED_DIR="$build/corpus/checkpoint" "$build/fuzz/fuzz_checkpoint" -runs=0 "$build/corpus/checkpoint" >/dev/null 2>&1 || true
mkdir -p "$build/corpus/number"
i=0
for text in '15' '15 m3/h' '-2.5e3' '.5' '1e308' '100mm' '3.2 m' '0.000001' '7E-3 MPa'; do
  printf '\001%s' "$text" >"$build/corpus/number/seed_$i"
  i=$((i + 1))
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:print_stacktrace=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}
status=0
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  [[ -x "$exe" ]] || { echo "fuzz: no target '$t' (have: measurements mixes circuit number corrected_model checkpoint)"; exit 2; }
  crashes="$build/crashes/$t"
  mkdir -p "$crashes"
  dict=()
  [[ -f "bench/fuzz/$t.dict" ]] && dict=(-dict="bench/fuzz/$t.dict")
  echo "fuzz: $t for ${seconds} s (corpus $build/corpus/$t, crashes $crashes)"
  max_len=4096
  [[ "$t" == checkpoint ]] && max_len=32768  # an engine state of a few spheres is a few kB
  if ! nice -n 19 "$exe" "$build/corpus/$t" "${dict[@]}" -max_total_time="$seconds" \
      -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$crashes/" >"$build/fuzz_$t.log" 2>&1; then
    echo "fuzz: $t FAILED; see $build/fuzz_$t.log and $crashes/"
    grep -E "ERROR|property broken|SUMMARY" "$build/fuzz_$t.log" | head -5 || true
    status=1
  else
    grep -E "stat::number_of_executed_units|cov: " "$build/fuzz_$t.log" | tail -2 || true
  fi
done
exit $status
