#!/usr/bin/env python3
"""E_dx and E_dl at a face, a 90-degree edge and a corner of a cube mesh wall, and their orders.

Runs `sphbim eval` (the first argument, default build/release/server/cli/sphbim) on the cube
[0, 6R]^3 with the fluid inside, the field sin(0.7x + 0.4y + 0.5z + 0.3), at R/dx = R/dl = 4, 8,
16, 32, with the lattice's sites on the walls' planes (offset 0) and offset by half a spacing,
and prints each error and the order between successive resolutions, with the whole-process time
of each evaluation. Standard library only.
"""
import json
import math
import subprocess
import sys
import time

SPHBIM = sys.argv[1] if len(sys.argv) > 1 else "build/release/server/cli/sphbim"
RESOLUTIONS = [4, 8, 16, 32]
PROBES = {"face": [0, 3, 3], "edge": [0, 0, 3], "corner": [0, 0, 0], "near edge": [0.3, 0.3, 3]}
LATTICES = {"on the planes": [0, 0, 0], "offset": [0.5, 0.5, 0.5]}


def cube(size):
    v = [[x, y, z] for z in (0, size) for y in (0, size) for x in (0, size)]
    # Vertex i = x + 2y + 4z (bits); each face two triangles, counter-clockwise from outside.
    t = [[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6], [0, 1, 5], [0, 5, 4],
         [1, 3, 7], [1, 7, 5], [3, 2, 6], [3, 6, 7], [2, 0, 4], [2, 4, 6]]
    return {"type": "mesh", "vertices": v, "triangles": t, "fluid": "inside"}


def evaluate(point, resolution, offset):
    scene = {"dimension": 3, "wall": cube(6),
             "field": {"type": "sine", "A": 1, "k": [0.7, 0.4, 0.5], "p": 0.3},
             "particles": {"R_over_dx": resolution, "offset": offset},
             "faces": {"R_over_dl": resolution}, "probes": {"points": [point]}}
    start = time.perf_counter()
    out = subprocess.run([SPHBIM, "eval", "-"], input=json.dumps(scene), capture_output=True,
                         text=True, check=True)
    seconds = time.perf_counter() - start
    probe = json.loads(out.stdout)["probes"][0]
    return probe["errors"]["E_dx"], probe["errors"]["E_dl"], seconds, probe["cost"]


def order(a, b):
    return math.log2(abs(a) / abs(b)) if a and b else float("nan")


for name, point in PROBES.items():
    for lattice, offset in LATTICES.items():
        rows = [(r, *evaluate(point, r, offset)) for r in RESOLUTIONS]
        print(f"{name} ({lattice}):")
        for i, (r, e_dx, e_dl, seconds, cost) in enumerate(rows):
            orders = ""
            if i > 0:
                orders = (f"  orders E_dx {order(rows[i - 1][1], e_dx):.2f}"
                          f" E_dl {order(rows[i - 1][2], e_dl):.2f}")
            print(f"  R/dx = R/dl = {r:3d}: E_dx {e_dx:.2e} E_dl {e_dl:.2e}  {seconds:.2f} s"
                  f"  ({cost['particles']} particles, {cost['faces']} face points){orders}")
