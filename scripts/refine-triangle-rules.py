#!/usr/bin/env python3
"""Refines the symmetric triangle rules of engine/src/numerics/triangle_rules.cpp.

Each rule is a list of orbits of the barycentric permutation group: S3 (the centroid),
S21 (a, a, 1 - 2a: 3 points) and S111 (a, b, 1 - a - b: 6 points), each with one weight (a
fraction of the area). Starting from the published values, Gauss-Newton on the moment
equations  sum_k w_k x_k^i y_k^j = 2 i! j! / (i + j + 2)!  for every i + j <= degree, in 60-digit
arithmetic (mpmath), drives the residual to ~1e-50; the script prints the residual, the first
failing degree-(d+1) moment and each coefficient rounded to the nearest double (repr), which is
what the C++ table holds. Run: python3 scripts/refine-triangle-rules.py
"""
import mpmath as mp

mp.mp.dps = 60

# Starting values: (kind, parameters..., weight); `fixed` names a parameter held at its start
# value where the rule is one member of a family (degree 7: 9 unknowns, 8 equations).
RULES = {
    1: ([("S3", 1)], None),
    2: ([("S21", mp.mpf(1) / 6, mp.mpf(1) / 3)], None),
    # Strang and Fix (1973), 6 points, all weights 1/6.
    3: ([("S111", "0.659027622374092", "0.231933368553031", mp.mpf(1) / 6)], None),
    # Dunavant (1985) degrees 4, 5, 6, 8.
    4: ([("S21", "0.445948490915965", "0.223381589678011"),
         ("S21", "0.091576213509771", "0.109951743655322")], None),
    5: ([("S3", "0.225"),
         ("S21", "0.470142064105115", "0.132394152788506"),
         ("S21", "0.101286507323456", "0.125939180544827")], None),
    6: ([("S21", "0.249286745170910", "0.116786275726379"),
         ("S21", "0.063089014491502", "0.050844906370207"),
         ("S111", "0.053145049844817", "0.310352451033784", "0.082851075618374")], None),
    # Witherden and Vincent (2015), 15 points, given on the triangle (-1,-1), (1,-1), (-1,1):
    # barycentric = (x + 1) / 2, weight = w / 2.
    7: ([("S21", "W0.93253870289082430257005654739836752385", "0.033090100221584262071955896945834891238"),
         ("S21", "W0.51684523480919288209962646032443600082", "0.25588834246031114556580247036929262133"),
         ("S21", "W0.051380614990563531580838528101628435036", "0.15417329237197213566964304166748277293"),
         ("S111", "W0.90592671069480953331718004928623004897", "W0.60263337040529682139529859997000987842",
          "0.11175746580639956167963262884202819059")], (3, 2)),
    8: ([("S3", "0.144315607677787"),
         ("S21", "0.459292588292723", "0.095091634267285"),
         ("S21", "0.170569307751760", "0.103217370534718"),
         ("S21", "0.050547228317031", "0.032458497623198"),
         ("S111", "0.008394777409958", "0.263112829634638", "0.027230314174435")], None),
}


def value(text, is_weight, from_wv):
    if isinstance(text, str) and text.startswith("W"):  # a Witherden-Vincent coordinate -x
        return (1 - mp.mpf(text[1:])) / 2
    v = mp.mpf(text)
    return v / 2 if (from_wv and is_weight) else v


def unpack(orbits, degree):
    params, shape = [], []
    for orbit in orbits:
        kind, values = orbit[0], orbit[1:]
        shape.append((kind, len(values)))
        for k, v in enumerate(values):
            params.append(value(v, k == len(values) - 1, degree == 7))
    return params, shape


def points(params, shape):
    out, k = [], 0
    for kind, count in shape:
        p = params[k:k + count]
        k += count
        if kind == "S3":
            out.append(((mp.mpf(1) / 3,) * 3, p[0]))
        elif kind == "S21":
            a = p[0]
            for q in [(a, a, 1 - 2 * a), (a, 1 - 2 * a, a), (1 - 2 * a, a, a)]:
                out.append((q, p[1]))
        else:
            a, b = p[0], p[1]
            c = 1 - a - b
            for q in [(a, b, c), (a, c, b), (b, a, c), (b, c, a), (c, a, b), (c, b, a)]:
                out.append((q, p[2]))
    return out


def exact(i, j):
    return 2 * mp.factorial(i) * mp.factorial(j) / mp.factorial(i + j + 2)


def residual(params, shape, degree):
    pts = points(params, shape)
    return [sum(w * q[1] ** i * q[2] ** j for q, w in pts) - exact(i, j)
            for i in range(degree + 1) for j in range(degree + 1 - i)]


def refine(degree):
    orbits, fixed = RULES[degree]
    params, shape = unpack(orbits, degree)
    free = list(range(len(params)))
    if fixed is not None:
        free.remove(sum(c for _, c in shape[:fixed[0]]) + fixed[1])
    h = mp.mpf(10) ** -28
    for _ in range(8):
        r = mp.matrix(residual(params, shape, degree))
        J = mp.matrix(len(r), len(free))
        for col, k in enumerate(free):
            shifted = list(params)
            shifted[k] += h
            rk = residual(shifted, shape, degree)
            for row in range(len(r)):
                J[row, col] = (rk[row] - r[row]) / h
        step = mp.lu_solve(J.T * J, J.T * r)
        for col, k in enumerate(free):
            params[k] -= step[col]
    r = residual(params, shape, degree)
    pts = points(params, shape)
    above = max(abs(sum(w * q[1] ** i * q[2] ** (degree + 1 - i) for q, w in pts)
                    - exact(i, degree + 1 - i)) for i in range(degree + 2))
    print(f"degree {degree}: {len(pts)} points, residual {mp.nstr(max(abs(x) for x in r), 3)},"
          f" worst degree-{degree + 1} moment error {mp.nstr(above, 3)},"
          f" min weight {mp.nstr(min(w for _, w in pts), 6)},"
          f" min coordinate {mp.nstr(min(min(q) for q, _ in pts), 6)}")
    k = 0
    for kind, count in shape:
        print("  ", kind, ", ".join(repr(float(x)) for x in params[k:k + count]))
        k += count


for d in sorted(RULES):
    refine(d)
