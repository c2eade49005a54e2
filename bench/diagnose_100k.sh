#!/usr/bin/env bash
# Benchmark (not a test): `pumpsim diagnose` on a 100,000-row synthetic table, which issue 3 asks
# to finish in under a minute on this machine. The table is kaplan plus an injected wall stress
# in an undeclared covariate column, 2 % noise. Usage: bench/diagnose_100k.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
pumpsim="$build/pumpsim"
[ -x "$pumpsim" ] || { echo "no $pumpsim: build first (cmake -S . -B $build && cmake --build $build -j2)" >&2; exit 1; }
work="$(mktemp -d /tmp/pumpsim_bench_diagnose.XXXXXX)"
trap 'rm -rf "$work"' EXIT

"$pumpsim" synth --rows 100000 --flows-m3h 10,15,20,25,30 --diameters-mm 80,100,125,150 \
  --effect covariate_linear --covariate fines_pct --param a=0 --param b=400 \
  --random-covariate fines_pct=0:10 --random-covariate dummy_temperature_C=5:35 \
  --noise-percent 2 --seed 1 --out "$work/big.csv"

# Wall time is what the issue asks for; CPU time (user + sys) shows what a busy machine hides.
TIMEFORMAT="diagnose on 100,000 rows: %R s wall, %U s user + %S s sys CPU (limit: 60 s wall)"
time "$pumpsim" diagnose --data "$work/big.csv" --out "$work/diag" --quiet
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) (other jobs share the cores)"
grep -E '"effect"|"covariate"' "$work/diag/diagnosis.json" | head -2
