#!/usr/bin/env python3
"""How far the reduced DEM's horizontal loss is from the pumping test as one factor, and how well
it ranks the rows: reads DEM results (default: the bundled data/dem/pump_results/*.json) and the
measured rows (data/pumping_test.csv); prints per row the DEM / measured ratio, Pearson's r, and
the MAPE of the DEM divided by one factor fitted on all rows (in fit) and on the other mixes only
(leave one mix out, the honest figure). docs/dem-model.md.

usage: scripts/dem_factor.py [RESULTS_DIR]
"""
import csv
import glob
import json
import math
import os
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
folder = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, "data", "dem", "pump_results")
measured = {}
with open(os.path.join(root, "data", "pumping_test.csv")) as f:
    for r in csv.DictReader(line for line in f if not line.startswith("#")):
        measured[(r["mix_id"], float(r["piston_speed_m_s"]))] = (r["test_id"], float(r["measured_MPa_per_m"]))
rows = []
for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
    j = json.load(open(path))
    key = min((k for k in measured if k[0] == j["mix"]), key=lambda k: abs(k[1] - j["piston_speed_m_s"]),
              default=None)
    if key is None or abs(key[1] - j["piston_speed_m_s"]) > 0.01 * key[1]:
        sys.exit(f"{path}: no measured row for mix {j['mix']} at {j['piston_speed_m_s']} m/s")
    test_id, loss = measured[key]
    rows.append((test_id, key[0], loss, j["horizontal_loss_MPa_per_m"], j["reduction"]))
if len(rows) < 3:
    sys.exit(f"{folder}: {len(rows)} results; need at least 3")
rows.sort()
print(f"{'row':<7} {'measured':>9} {'DEM':>8} {'DEM/measured':>13}  reduction   (MPa/m)")
for test_id, _, m, d, red in rows:
    print(f"{test_id:<7} {m:9.4f} {d:8.4f} {d / m:13.2f}  {red}")
m = [r[2] for r in rows]
d = [r[3] for r in rows]
mm, dm = sum(m) / len(m), sum(d) / len(d)
r = sum((a - mm) * (b - dm) for a, b in zip(m, d)) / math.sqrt(
    sum((a - mm) ** 2 for a in m) * sum((b - dm) ** 2 for b in d))
ratios = [b / a for a, b in zip(m, d)]
print(f"rows {len(rows)}; DEM / measured {min(ratios):.2f} .. {max(ratios):.2f} (mean {sum(ratios) / len(ratios):.2f}); "
      f"Pearson r = {r:.3f}")


def mape(pairs, k):
    return 100 * sum(abs(b / k - a) / a for a, b in pairs) / len(pairs)


k_all = sum(d) / sum(m)
print(f"one factor on all rows (sum DEM / sum measured) = {k_all:.3f}: MAPE {mape(list(zip(m, d)), k_all):.2f} % (in fit)")
errors = []
for mix in sorted({r[1] for r in rows}):
    train = [(r[2], r[3]) for r in rows if r[1] != mix]
    k = sum(b for _, b in train) / sum(a for a, _ in train)
    errors += [abs(r[3] / k - r[2]) / r[2] for r in rows if r[1] == mix]
print(f"the factor fitted on the other mixes (leave one mix out): MAPE {100 * sum(errors) / len(errors):.2f} %")
