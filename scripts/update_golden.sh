#!/usr/bin/env bash
# Regenerates the golden outputs in tests/golden/<case>/ with the Release build (build/): runs each
# case's command (tests/golden/test_golden.cpp, golden_cases()) and stores the files it compares,
# with each case's README.md saying the command. Then runs the golden test once to show the new
# files pass. A change that moves results commits the new files in a commit of its own, whose
# message says what moved and why (tests/golden/README.md).
#
#   scripts/update_golden.sh                    # every case
#   scripts/update_golden.sh "Golden: dem pump*"  # the cases whose test names match (Catch2 test spec)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
if grep -q '^PUMPSIM_SANITIZE:BOOL=ON' build/CMakeCache.txt; then
  echo "update_golden.sh: build/ is a sanitized build; the golden files hold the Release build's outputs" >&2
  exit 2
fi
cmake --build build -j"$(nproc)" --target pumpsim test_golden
spec=("${@:-[golden]}")
export OMP_WAIT_POLICY=passive
PUMPSIM_GOLDEN_UPDATE=1 build/tests/test_golden "${spec[@]}"
build/tests/test_golden "${spec[@]}"
git status --short tests/golden
