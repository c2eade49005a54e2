#!/usr/bin/env bash
# The whole check, what CI runs (.ci/run): installs what is missing, then
#   1. builds pumpsim and its tests (Release, build/);
#   2. static checks: scripts/check_static.sh (cppcheck and clang-tidy; PUMPSIM_CLANG_TIDY=0 skips
#      clang-tidy), in the background while step 3 builds: they read only the sources and build/'s
#      compilation database, one unity batch at a time (their output is printed when the sanitized
#      build is done; a finding fails the script there);
#   3. builds it again with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/, gcc, -Og,
#      assertions on, the batched contact laws for the x86-64 baseline only) and runs the whole test
#      suite under them (but the golden outputs, which hold the Release build's bits): any report fails;
#   4. runs the whole test suite on the Release build.
# Both builds are unity builds (CMAKE_UNITY_BUILD, 10 files a translation unit): the headers
# (nlohmann/json, fmt, Catch2, the standard library) are parsed and their templates instantiated
# once per batch instead of once per file, about half the CPU of a build (docs/reliability.md, CI
# time). The results are the same bits (the golden test passes on both); a developer's build/ may
# be configured without it. A test file's local helpers must then not share a name with another
# test file's of the same executable.
# Any failing step stops the script with a non-zero exit. docs/reliability.md.
#
# PUMPSIM_SKIP_SANITIZE=1 skips step 3 and PUMPSIM_SKIP_STATIC=1 step 2 (for quick local runs;
# CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
start=$SECONDS
stamp() { echo "test.sh: $1 ($((SECONDS - start)) s)"; }
# Each build and test step says its wall and CPU time (user + sys of its processes).
TIMEFORMAT="test.sh: the step above took %R s wall, %U s user + %S s sys CPU"
# Ninja, when installed, for a new build folder (a configured folder keeps its generator): with
# Make, a target's objects wait until the libraries it links are built, so a long file holds one
# core idle at each library boundary; with Ninja only the links wait.
generator() { if [[ ! -f "$1/CMakeCache.txt" ]] && command -v ninja >/dev/null; then echo "-GNinja"; fi; }
# ctest runs two tests at once on the two cores, so a test with two OpenMP threads shares a core:
# libgomp's default spinning at barriers then burns the CPU the other thread needs (docs/benchmarks.md,
# the wait policy: 51 s of CPU instead of 6 s). Threads that wait sleep instead; the results
# are the same bits.
export OMP_WAIT_POLICY=passive

./scripts/setup.sh
unity=(-DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=10)
# shellcheck disable=SC2046  # no generator flag at all is an empty word list
cmake -S . -B build $(generator build) -DCMAKE_BUILD_TYPE=Release "${unity[@]}" >/dev/null
time cmake --build build -j"$jobs"
stamp "release build done"

static_pid=""
if [[ "${PUMPSIM_SKIP_STATIC:-0}" != 1 ]]; then
  static_log=build/check_static.log
  # The static checks read build/'s compilation database, its unity batches (check_static.sh).
  { time ./scripts/check_static.sh build; } >"$static_log" 2>&1 &
  static_pid=$!
  # A step that fails before the result is read leaves no checks running behind the script.
  trap '[[ -n "$static_pid" ]] && kill "$static_pid" 2>/dev/null' EXIT
fi
# The static checks' result (after the sanitized build, or at once when it is skipped).
finish_static() {
  [[ -n "$static_pid" ]] || return 0
  local rc=0
  wait "$static_pid" || rc=$?
  static_pid=""
  cat "$static_log"
  if ((rc != 0)); then
    echo "test.sh: static checks failed (exit $rc)"
    exit "$rc"
  fi
  stamp "static checks done"
}

if [[ "${PUMPSIM_SKIP_SANITIZE:-0}" != 1 ]]; then
  # -Og with line tables: the optimisations that keep the code debuggable, readable stacks, and
  # assert() left on. Against -O1 (what ASan's documentation suggests) the build takes 246 s
  # instead of about 380 and the suite 297 s instead of 259 (docs/reliability.md, CI time).
  # shellcheck disable=SC2046
  cmake -S . -B build-asan $(generator build-asan) -DPUMPSIM_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-Og -g1" "${unity[@]}" >/dev/null
  time cmake --build build-asan -j"$jobs"
  stamp "sanitized build done"
  finish_static
  # Any report aborts the test (a failure). LeakSanitizer needs ptrace-like thread suspension,
  # which some CI sandboxes forbid: probe it and say so if leaks cannot be checked here.
  export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1
  export ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1:print_stacktrace=1:check_initialization_order=1
  probe=$(build-asan/tests/test_core --list-test-names-only 2>&1 >/dev/null || true)
  if grep -q "LeakSanitizer" <<<"$probe"; then
    echo "test.sh: LeakSanitizer cannot run in this environment; leak checks are off:"
    echo "$probe" | head -3
    ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}
  fi
  time ctest --test-dir build-asan --output-on-failure -j"$jobs"
  stamp "sanitized test suite passed"
fi

finish_static
time ctest --test-dir build --output-on-failure -j"$jobs"
stamp "release test suite passed"
