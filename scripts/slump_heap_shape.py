#!/usr/bin/env python3
"""The shape of slumped heaps: how far each is from round, from its final VTK snapshot.

  scripts/slump_heap_shape.py FOLDER [FOLDER ...]

FOLDER is a fill's output folder of `pumpsim dem slump` (summary.json and vtk/slump_final.vtk;
DIR/MIX/seed-N with several fills). Per folder, one line:
  - the difference of the two diameters (largest - perpendicular, mm, summary.json; GB/T 50080
    takes their mean when it is below 50 mm),
  - the distance of the heap's mass centre from the cone's axis (x = y = 0), mm (spheres weighted
    by r^3, one density),
  - the heap's reach in each 30 degree sector about the axis: 2 x the 98th percentile of the
    spheres' outer radius (distance + r) in the sector, mm; its smallest and largest.
Reads only the files named; writes nothing.
"""
import json
import math
import os
import sys


def read_vtk(path):
    """Positions and radii from a pumpsim ASCII VTK polydata file."""
    with open(path) as f:
        lines = f.read().split("\n")
    start = next(k for k, line in enumerate(lines) if line.startswith("POINTS"))
    n = int(lines[start].split()[1])
    points = [tuple(map(float, lines[start + 1 + k].split())) for k in range(n)]
    radius_at = next(k for k, line in enumerate(lines) if line.startswith("SCALARS radius_m"))
    radii = [float(lines[radius_at + 2 + k]) for k in range(n)]  # after the LOOKUP_TABLE line
    return points, radii


def shape(folder):
    summary = json.load(open(os.path.join(folder, "summary.json")))
    points, radii = read_vtk(os.path.join(folder, "vtk", "slump_final.vtk"))
    weights = [r ** 3 for r in radii]
    total = sum(weights)
    cx = sum(w * p[0] for w, p in zip(weights, points)) / total
    cy = sum(w * p[1] for w, p in zip(weights, points)) / total
    sectors = {}
    for (x, y, _), r in zip(points, radii):
        k = int((math.degrees(math.atan2(y, x)) % 360) // 30)
        sectors.setdefault(k, []).append(math.hypot(x, y) + r)
    reach = [2000 * sorted(v)[int(0.98 * len(v))] for v in sectors.values()]
    return (summary["largest_diameter_mm"] - summary["perpendicular_diameter_mm"],
            1000 * math.hypot(cx, cy), min(reach), max(reach))


def main(folders):
    if not folders:
        print(__doc__.strip())
        return 2
    print("folder | diameters' difference mm | mass centre off the axis mm | sectors' reach mm")
    for folder in folders:
        diff, off, lo, hi = shape(folder)
        print(f"{folder} | {diff:.1f} | {off:.1f} | {lo:.0f}-{hi:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
