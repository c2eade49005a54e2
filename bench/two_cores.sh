#!/usr/bin/env bash
# What two cores of this machine give the DEM bench at most: in turn, round by round,
#   one  - one process on 1 thread, alone;
#   pair - two such processes at once, one per core (no shared data, no barrier: the best any
#          2-thread run could do here is their summed rate);
#   two  - one process on 2 threads (OpenMP).
# Each run's rate is the bench's own timed phase (particle-steps/s from --json). Prints every round
# and the medians of pair/one and two/one: pair/one is the machine's ceiling for a 2-thread speed-up,
# two/one the engine's; their gap is what the engine loses to its barriers and halos.
# usage: bench/two_cores.sh PUMPSIM BED.state [STEPS=3000] [ROUNDS=3] [dem bench flags...]
# (a settled bed: pumpsim dem bench --steps 1 --state BED.state; docs/benchmarks.md)
set -euo pipefail
if [[ $# -lt 2 ]]; then sed -n '2,11p' "$0"; exit 2; fi
pumpsim=$1 state=$2 steps=${3:-3000} rounds=${4:-3}
shift $(( $# >= 4 ? 4 : $# ))
[[ -f $state ]] || { echo "two_cores: no settled bed at $state (write one with: $pumpsim dem bench --steps 1 --state $state)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$1"; }
bench() { "$pumpsim" dem bench --state "$state" --steps "$steps" --threads "$1" "${@:3}" --json > "$2" 2>/dev/null; }
echo "round one pair(a+b) two pair/one two/one"
for ((r = 1; r <= rounds; ++r)); do
  bench 1 "$tmp/one.json" "$@"
  taskset -c 0 "$pumpsim" dem bench --state "$state" --steps "$steps" --threads 1 "$@" --json > "$tmp/a.json" 2>/dev/null &
  taskset -c 1 "$pumpsim" dem bench --state "$state" --steps "$steps" --threads 1 "$@" --json > "$tmp/b.json" 2>/dev/null &
  wait
  bench 2 "$tmp/two.json" "$@"
  python3 - "$r" "$(rate "$tmp/one.json")" "$(rate "$tmp/a.json")" "$(rate "$tmp/b.json")" "$(rate "$tmp/two.json")" \
    >> "$tmp/rounds.txt" <<'PY'
import sys
r, one, a, b, two = sys.argv[1], *map(float, sys.argv[2:])
print(f"{r} {one:.4e} {a + b:.4e}({a:.3e}+{b:.3e}) {two:.4e} {(a + b) / one:.3f} {two / one:.3f}")
PY
  tail -1 "$tmp/rounds.txt"
done
python3 - "$tmp/rounds.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
pair = statistics.median(float(r[4]) for r in rows)
two = statistics.median(float(r[5]) for r in rows)
print(f"median over {len(rows)} rounds: pair/one {pair:.3f} (the machine's ceiling), two/one {two:.3f} (the engine)")
PY
