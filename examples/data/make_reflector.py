#!/usr/bin/env python3
"""Writes examples/data/reflector.obj: the antenna of examples/dish_srp.json.

A dish of 0.6 m radius, 0.15 m deep, opening toward +x, modelled as 24 flat gores of a cone around
a flat hub: each gore is a planar quad (two lines through the cone's apex are coplanar), so each is
a receiver of its own (a curved CAD dish, thousands of facets of distinct normals, would only cast
shadows: see docs/models.md, "Receivers"). Rim centred on the origin of the file; the scenario
places it. Run from the repository root: /usr/bin/python3 examples/data/make_reflector.py
"""
import math
import os

GORES = 24
R_HUB, R_RIM, DEPTH = 0.12, 0.6, 0.15


def main():
    # x rises from the hub to the rim: x = DEPTH * (r - R_HUB) / (R_RIM - R_HUB) - DEPTH (rim at x = 0).
    def point(r, k):
        a = 2 * math.pi * k / GORES
        x = DEPTH * (r - R_HUB) / (R_RIM - R_HUB) - DEPTH
        return (x, r * math.cos(a), r * math.sin(a))

    vertices = [(-DEPTH, 0.0, 0.0)]  # hub centre
    vertices += [point(R_HUB, k) for k in range(GORES)]
    vertices += [point(R_RIM, k) for k in range(GORES)]
    hub = lambda k: 2 + k % GORES  # 1-based OBJ indices
    rim = lambda k: 2 + GORES + k % GORES
    faces = []
    # Wound so that the normals point out of the concave side (toward +x): the side that faces
    # the sky the antenna looks at.
    for k in range(GORES):
        faces.append((1, hub(k), hub(k + 1)))
        faces.append((hub(k), rim(k + 1), hub(k + 1)))
        faces.append((hub(k), rim(k), rim(k + 1)))
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reflector.obj")
    with open(path, "w", encoding="ascii") as f:
        f.write("# examples/data/make_reflector.py: a 24-gore conical reflector, 0.6 m radius, opening to +x\n")
        for v in vertices:
            f.write("v %.9f %.9f %.9f\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % t)
    print("wrote", path, len(vertices), "vertices", len(faces), "triangles")


if __name__ == "__main__":
    main()
