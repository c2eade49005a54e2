#!/usr/bin/env python3
"""The closed loop on the DEM (docs/dem-pump.md, "Closing the loop on the DEM"): compares folders of
DEM pump results (one summary per row of data/pumping_test.csv, e.g. the bundled
data/dem/pump_results or a cache folder) with the measured rows, and fits the loop's second effect,
a wall stress c x tau0 added to the layer's yield stress (the DEM's --bulk-yield-factor c), once,
to the test.

For each folder: MAPE and bias (sign: (DEM - measured) / measured), Pearson r with the test.
With --fit FOLDER (results of the layer wall, c = 0): c from the DEM's own response. Raising the
layer's yield stress by c tau0 adds c tau0 A_wet to the force on the plug, A_wet the wetted wall the
run measured (summary wall_law.by_stage.horizontal.wetted_area_m2), so the loss per metre becomes
  loss(c) = loss(0) + c tau0 A_wet / (A_pipe L_plug)      (steady sliding: the force balance)
c minimises the sum of squared relative errors (a closed form); the error leaving one mix out
refits c on the other eight mixes for each mix. The DEM run at the fitted c (a second folder)
checks the linear response.

usage: scripts/dem_loop.py [--fit FOLDER] FOLDER...
"""
import csv
import glob
import json
import math
import os
import sys

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
measured = {}
with open(os.path.join(root, "data", "pumping_test.csv")) as f:
    for r in csv.DictReader(line for line in f if not line.startswith("#")):
        measured[(r["mix_id"], float(r["piston_speed_m_s"]))] = (r["test_id"], float(r["measured_MPa_per_m"]),
                                                                  float(r["tau0_Pa"]))


def load_all(folder):
    """Every horizontal-stage result of a measured row, by (test id, c)."""
    rows = {}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        j = json.load(open(path))
        if "mix" not in j or "horizontal_loss_MPa_per_m" not in j:
            continue
        key_fields = j.get("cache", {}).get("key", {})
        if key_fields.get("end_time_s", 0) is None:  # a whole case (no end time), not a horizontal-stage row
            continue
        key = min((k for k in measured if k[0] == j["mix"]), key=lambda k: abs(k[1] - j["piston_speed_m_s"]),
                  default=None)
        if key is None or abs(key[1] - j["piston_speed_m_s"]) > 0.01 * key[1]:
            continue
        test_id, loss, tau0 = measured[key]
        law = j.get("wall_law") or {"law": "Coulomb friction"}
        stage = (law.get("by_stage") or {}).get("horizontal") or {}
        c = law.get("bulk_yield_factor", 0.0)
        rows[(test_id, c if law["law"] != "Coulomb friction" else -1.0)] = dict(
            mix=key[0], measured=loss, tau0=tau0, dem=j["horizontal_loss_MPa_per_m"], wetted=stage.get("wetted_area_m2"),
            plug=j["plug_length_m"], law=law["law"], c=c, share=stage.get("share_of_pipe_axial_force"))
    return rows


def by_step(folder):
    """The folder's results, one dict of rows (by test id) per wall law and c."""
    steps = {}
    for (test_id, c), r in load_all(folder).items():
        steps.setdefault(c, {})[test_id] = r
    return steps


def stats(pairs):
    rel = [(d - m) / m for m, d in pairs]
    mape = 100 * sum(abs(x) for x in rel) / len(rel)
    bias = 100 * sum(rel) / len(rel)
    ms, ds = [p[0] for p in pairs], [p[1] for p in pairs]
    mm, dm = sum(ms) / len(ms), sum(ds) / len(ds)
    r = sum((a - mm) * (b - dm) for a, b in pairs) / math.sqrt(
        sum((a - mm) ** 2 for a in ms) * sum((b - dm) ** 2 for b in ds))
    return mape, bias, r


def slope(r):  # d loss / d c, MPa/m per unit c
    area = math.pi * 0.05 ** 2
    return r["tau0"] * r["wetted"] / (area * r["plug"]) / 1e6


def fit_c(rows):
    # minimise sum ((loss0 + c s - m) / m)^2: c = sum s (m - loss0) / m^2 / sum s^2 / m^2
    num = sum(slope(r) * (r["measured"] - r["dem"]) / r["measured"] ** 2 for r in rows)
    den = sum(slope(r) ** 2 / r["measured"] ** 2 for r in rows)
    return num / den


args = sys.argv[1:]
fit = None
if len(args) >= 2 and args[0] == "--fit":
    fit = args[1]
    args = args[2:]
for folder in args + ([fit] if fit else []):
    steps = by_step(folder)
    if not steps:
        sys.exit(f"{folder}: no DEM results of the measured rows")
    for c in sorted(steps):
        rows = steps[c]
        mape, bias, r = stats([(x["measured"], x["dem"]) for x in rows.values()])
        x0 = next(iter(rows.values()))
        law = x0["law"] + (f" + {c:g} tau0" if c > 0 else "")
        print(f"{folder}: {len(rows)} rows, {law}: MAPE {mape:.2f} %, bias {bias:+.2f} %, r = {r:.3f}")
if fit:
    steps = by_step(fit)
    base = steps.get(0.0)
    if not base or any(x["wetted"] is None for x in base.values()):
        sys.exit(f"{fit}: --fit needs the layer's results at c = 0 (with their wetted area)")
    runs = sorted(c for c in steps if c > 0 and set(steps[c]) == set(base))
    if runs:
        # The DEM's own response measured: the secant from c = 0 to the last c run on every row.
        c1 = runs[-1]
        for t, x in base.items():
            x["slope"] = (steps[c1][t]["dem"] - x["dem"]) / c1
        how = f"the secant of the DEM's response from c = 0 to c = {c1:g} (both run on every row)"
    else:
        for x in base.values():
            x["slope"] = slope(x)
        how = "the force balance over the wetted wall (dloss/dc = tau0 A_wet / (A_pipe L))"

    def fit_c(rows):
        num = sum(x["slope"] * (x["measured"] - x["dem"]) / x["measured"] ** 2 for x in rows)
        den = sum(x["slope"] ** 2 / x["measured"] ** 2 for x in rows)
        return num / den

    rows = base
    c = fit_c(list(rows.values()))
    pairs = [(x["measured"], x["dem"] + c * x["slope"]) for x in rows.values()]
    mape, bias, r = stats(pairs)
    print(f"response: {how}")
    print(f"fitted c = {c:.3f} (one constant, all {len(rows)} rows): predicted MAPE {mape:.2f} %, bias {bias:+.2f} % (in fit)")
    errors, cs = [], []
    for mix in sorted({x["mix"] for x in rows.values()}):
        ck = fit_c([x for x in rows.values() if x["mix"] != mix])
        cs.append(ck)
        errors += [abs(x["dem"] + ck * x["slope"] - x["measured"]) / x["measured"] for x in rows.values() if x["mix"] == mix]
    print(f"leave one mix out: MAPE {100 * sum(errors) / len(errors):.2f} % (c from {min(cs):.3f} to {max(cs):.3f})")
    header = "".join(f" {'c=' + format(k, 'g'):>9}" for k in runs)
    print(f"{'row':<7} {'measured':>9} {'c=0':>9}{header} {'fitted c':>9}  (MPa/m)")
    for t in sorted(rows):
        x = rows[t]
        cols = "".join(f" {steps[k][t]['dem']:9.4f}" for k in runs)
        print(f"{t:<7} {x['measured']:9.4f} {x['dem']:9.4f}{cols} {x['dem'] + c * x['slope']:9.4f}")
