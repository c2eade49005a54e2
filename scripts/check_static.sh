#!/usr/bin/env bash
# Static checks of pumpsim's own code; any finding fails (exit 1). Run by scripts/test.sh (CI).
#
#   scripts/check_static.sh [--deep] [BUILD_DIR]   default build/ (its compile_commands.json is
#                                                  used; the folder is configured if it has none)
#
# - cppcheck 2.10: --enable=warning,style,performance,portability on every file compiled by the
#   project (src, models, validation, tests; not bench/fuzz), minus the ids listed with reasons in
#   .cppcheck-suppressions. Inline `// cppcheck-suppress id` comments are honoured.
# - clang-tidy 14: the checks of .clang-tidy (bugprone, performance, openmp-exception-escape, three
#   misc checks), warnings as errors, on src/, models/ and validation/, and on their headers. Tests
#   are left out of clang-tidy: Catch2's macros trip bugprone checks inside the library's own code
#   and triple the time.
# - A unity build's database (CMAKE_UNITY_BUILD, what CI's build/ is) lists batches that #include
#   ten sources each: both tools then read each batch once, the headers parsed once per batch
#   instead of once per file (clang-tidy 118 CPU-s instead of 486, docs/reliability.md), and report
#   a finding at its line of the source file (the sources are not headers to either tool: the checks
#   that treat headers differently go by the file's extension). bugprone-suspicious-include, which
#   would flag the batches' own #include of a .cpp, is then replaced by a search of the sources for
#   such an #include. A per-file database (a build configured with -DCMAKE_UNITY_BUILD=OFF) is
#   checked file by file, with the same checks.
# - --deep (not CI): clang-tidy also runs the Clang static analyzer's path-sensitive checks
#   (clang-analyzer-core.*, clang-analyzer-cplusplus.*, clang-analyzer-deadcode.DeadStores). They
#   are about 40 % of clang-tidy's CPU time (engine/simulation.cpp: 166 s with them, 8.5 s
#   without) and had found nothing; run them before a release or after a large change.
set -euo pipefail
cd "$(dirname "$0")/.."
deep=0
if [[ "${1:-}" == --deep ]]; then
  deep=1
  shift
fi
build=${1:-build}
jobs=$(nproc)
if [[ ! -f "$build/compile_commands.json" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
root=$(pwd)
status=0
unity=0
if grep -q '/Unity/unity_' "$build/compile_commands.json"; then unity=1; fi
build_abs=$(cd "$build" && pwd)

start=$SECONDS
echo "static: cppcheck on the project's sources ($build/compile_commands.json)"
mkdir -p "$build/cppcheck"
if ! cppcheck --project="$build/compile_commands.json" --std=c++17 \
    --enable=warning,style,performance,portability --inline-suppr \
    --suppressions-list=.cppcheck-suppressions -i"$root/bench" \
    --cppcheck-build-dir="$build/cppcheck" -j"$jobs" --quiet --error-exitcode=1 \
    --template='{file}:{line}:{column}: {severity}: {message} [{id}]'; then
  echo "static: cppcheck found problems (above)"
  status=1
fi
echo "static: cppcheck took $((SECONDS - start)) s"

# PUMPSIM_CLANG_TIDY=0 skips clang-tidy (quick local runs).
if [[ "${PUMPSIM_CLANG_TIDY:-1}" != 1 ]]; then
  echo "static: clang-tidy skipped (PUMPSIM_CLANG_TIDY=0)"
  if ((status == 0)); then echo "static: cppcheck clean"; fi
  exit $status
fi

start=$SECONDS
# The sources of src/, models/ and validation/, or (unity) their batches and the sources kept out
# of a batch (those with flags of their own, engine/contact_batch.cpp).
mapfile -t files < <(grep -o '"file": *"[^"]*"' "$build/compile_commands.json" |
  sed -E 's/"file": *"(.*)"/\1/' | grep -E "^($root|$build_abs)/(src|models|validation)/" | sort -u)
# clang does not know GCC's -mtune-ctrl (models/dem/CMakeLists.txt): clang-tidy reads a copy of
# the compilation database without it.
db=$(mktemp -d)
sed -E 's/ -mtune-ctrl=[^ "]*//g' "$build/compile_commands.json" >"$db/compile_commands.json"
tidy=(clang-tidy-14 -p "$db" --quiet)
what="checks in .clang-tidy"
if ((unity)); then
  tidy+=("--checks=-bugprone-suspicious-include")
  what="$what; unity batches"
  if grep -rnE '#include[[:space:]]*[<"][^">]*\.(c|cc|cpp|cxx)[">]' src models validation tests bench; then
    echo "static: a source includes a .cpp file (above) [bugprone-suspicious-include]"
    status=1
  fi
fi
if ((deep)); then
  tidy+=("--checks=clang-analyzer-core.*,clang-analyzer-cplusplus.*,clang-analyzer-deadcode.DeadStores")
  what="checks in .clang-tidy and the static analyzer's (--deep)"
fi
echo "static: clang-tidy on ${#files[@]} files of src/, models/, validation/ ($what)"
log=$(mktemp)
if ! printf '%s\n' "${files[@]}" |
    xargs -P "$jobs" -n 1 "${tidy[@]}" >"$log" 2>&1; then
  grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Error while processing' "$log" || true
  echo "static: clang-tidy found problems (above)"
  status=1
fi
rm -rf "$log" "$db"
echo "static: clang-tidy took $((SECONDS - start)) s"
if ((status == 0)); then echo "static: clean"; fi
exit $status
