#!/usr/bin/env bash
# Static checks of pumpsim's own code; any finding fails (exit 1). Run by scripts/test.sh (CI).
#
#   scripts/check_static.sh [BUILD_DIR]      default build/ (its compile_commands.json is used;
#                                            the folder is configured if it has none)
#
# - cppcheck 2.10: --enable=warning,style,performance,portability on every file compiled by the
#   project (src, models, validation, tests; not bench/fuzz), minus the ids listed with reasons in
#   .cppcheck-suppressions. Inline `// cppcheck-suppress id` comments are honoured.
# - clang-tidy 14: the checks of .clang-tidy (bugprone, clang-analyzer core/cplusplus/dead stores,
#   performance, openmp-exception-escape, three misc checks), warnings as errors, on src/,
#   models/ and validation/, and on their headers. Tests are left out of clang-tidy: Catch2's
#   macros trip bugprone checks inside the library's own code and triple the time.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=$(nproc)
if [[ ! -f "$build/compile_commands.json" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
root=$(pwd)
status=0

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

# PUMPSIM_CLANG_TIDY=0 skips clang-tidy (scripts/test.sh does, in CI, until the code written after
# its last clean run has been brought clean: see README, section reliability).
if [[ "${PUMPSIM_CLANG_TIDY:-1}" != 1 ]]; then
  echo "static: clang-tidy skipped (PUMPSIM_CLANG_TIDY=0)"
  if ((status == 0)); then echo "static: cppcheck clean"; fi
  exit $status
fi

start=$SECONDS
mapfile -t files < <(grep -o '"file": *"[^"]*"' "$build/compile_commands.json" |
  sed -E 's/"file": *"(.*)"/\1/' | grep -E "^$root/(src|models|validation)/" | sort -u)
echo "static: clang-tidy on ${#files[@]} files of src/, models/, validation/ (checks in .clang-tidy)"
log=$(mktemp)
if ! printf '%s\n' "${files[@]}" |
    xargs -P "$jobs" -n 2 clang-tidy-14 -p "$build" --quiet >"$log" 2>&1; then
  grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Error while processing' "$log" || true
  echo "static: clang-tidy found problems (above)"
  status=1
fi
rm -f "$log"
echo "static: clang-tidy took $((SECONDS - start)) s"
if ((status == 0)); then echo "static: clean"; fi
exit $status
