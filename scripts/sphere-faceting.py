#!/usr/bin/env python3
"""A sphere of radius 2R against its mesh resolution: the faceting error beside E_dl and E_dx.

Runs `sphbim mesh sphere` and `sphbim eval` (the first argument, default
build/release/server/cli/sphbim) on the icosphere of radius 2R, fluid inside, subdivided 1 to 6
times (80 to 81 920 triangles), with the field sin(0.7x + 0.4y + 0.5z + 0.3). Two probes lie on
the line through a vertex of the icosahedron, which every subdivision keeps on the sphere: on
the wall at that vertex, and 0.5 R inside. The direction is the inward normal there.

- The faceting error of a term is its change from the faceted sphere to the smooth one. The
  smooth sphere's value is extrapolated from the two finest meshes, assuming the order 2 in the
  triangles' size h that the differences between levels show (printed: `order`).
- E_dl is that of the mesh's own triangles as the faces, one centroid point each (R/dl = 0.1,
  so no triangle is cut), as SPH codes with mesh walls use them; E_dx is at R/dx = 16, the
  lattice offset by half a spacing.
Standard library only.
"""
import json
import math
import subprocess
import sys
import time

SPHBIM = sys.argv[1] if len(sys.argv) > 1 else "build/release/server/cli/sphbim"
LEVELS = [1, 2, 3, 4, 5, 6]
RADIUS = 2.0


def sphere(level):
    out = subprocess.run([SPHBIM, "mesh", "sphere", "--radius", str(RADIUS), "--subdivisions",
                          str(level)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def evaluate(level):
    wall = sphere(level)
    v = wall["vertices"][0]  # a vertex of the icosahedron: on the sphere at every level
    norm = math.sqrt(sum(c * c for c in v))
    u = [c / norm for c in v]
    a, b, c = wall["vertices"][wall["triangles"][0][0]], *[
        wall["vertices"][i] for i in wall["triangles"][0][1:]]
    h = max(math.dist(p, q) for p, q in ((a, b), (b, c), (c, a)))
    scene = {"dimension": 3, "wall": wall,
             "field": {"type": "sine", "A": 1, "k": [0.7, 0.4, 0.5], "p": 0.3},
             "particles": {"R_over_dx": 16, "offset": [0.5, 0.5, 0.5]},
             "faces": {"R_over_dl": 0.1},
             "probes": {"points": [[RADIUS * x for x in u], [(RADIUS - 0.5) * x for x in u]],
                        "direction": [-x for x in u]}}
    start = time.perf_counter()
    out = subprocess.run([SPHBIM, "eval", "-"], input=json.dumps(scene), capture_output=True,
                         text=True, check=True)
    seconds = time.perf_counter() - start
    return len(wall["triangles"]), h, seconds, json.loads(out.stdout)["probes"]


rows = [(level, *evaluate(level)) for level in LEVELS]
for p, name in enumerate(["on the wall, at a vertex", "0.5 R inside"]):
    print(f"probe {name}:")
    series = {key: [r[4][p][key] if key == "gamma" else r[4][p][key]["exact"] for r in rows]
              for key in ("gamma", "fluid", "boundary")}
    smooth = {key: s[-1] + (s[-1] - s[-2]) / 3 for key, s in series.items()}
    for i, (level, triangles, h, seconds, probes) in enumerate(rows):
        q = probes[p]
        facet = {key: abs(series[key][i] - smooth[key]) / (1 if key == "gamma" else abs(smooth[key]))
                 for key in series}
        orders = ""
        if i >= 2:
            def order(key):
                d1 = series[key][i - 1] - series[key][i - 2]
                d2 = series[key][i] - series[key][i - 1]
                return math.log(abs(d1 / d2)) / math.log(2) / 1 if d2 else float("nan")
            # h halves per level: the differences fall as 2^order.
            orders = "  order " + " ".join(f"{k[0]} {order(k):.2f}" for k in series)
        print(f"  level {level} ({triangles:5d} triangles, h = {h:.3f} R): "
              f"gamma {q['gamma']:.6f} (faceting {facet['gamma']:.1e}), "
              f"faceting of F {facet['fluid']:.1e}, of B {facet['boundary']:.1e}; "
              f"E_dl {abs(q['errors']['E_dl']):.1e}, E_dx {abs(q['errors']['E_dx']):.1e}; "
              f"{seconds:.1f} s{orders}")
