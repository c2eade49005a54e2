#!/usr/bin/env bash
# A/B timing of two pumpsim builds on the DEM bench, both at once, one on each core (then the cores
# swapped): the host's speed drifts by 20-50 % over minutes, and running the two side by side lets
# the drift hit both alike, so their ratio is steadier than the absolute figures (use >= 3000 steps).
# usage: bench/ab_pumpsim.sh BUILD_A/pumpsim BUILD_B/pumpsim BED.state [STEPS=3000] [dem bench flags...]
# prints, per run, both particle-steps/s and B/A. Needs 2 cores and a settled bed (dem bench --state).
set -euo pipefail
if [[ $# -lt 3 ]]; then sed -n '2,6p' "$0"; exit 2; fi
a=$1 b=$2 state=$3 steps=${4:-3000}
shift $(( $# >= 4 ? 4 : 3 ))
[[ -f $state ]] || { echo "ab_pumpsim: no settled bed at $state (write one with: pumpsim dem bench --steps 1 --state $state)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$1"; }
for round in 1 2; do
  for cpus in "0 1" "1 0"; do
    read -r ca cb <<< "$cpus"
    taskset -c "$ca" "$a" dem bench --state "$state" --steps "$steps" --threads 1 "$@" --json > "$tmp/a.json" 2>/dev/null &
    taskset -c "$cb" "$b" dem bench --state "$state" --steps "$steps" --threads 1 "$@" --json > "$tmp/b.json" 2>/dev/null &
    wait
    ra=$(rate "$tmp/a.json") rb=$(rate "$tmp/b.json")
    python3 -c "import sys; a,b=map(float,sys.argv[1:]); print(f'A (cpu $ca) {a:.3e}  B (cpu $cb) {b:.3e}  B/A {b/a:.3f}')" "$ra" "$rb"
  done
done
