#!/usr/bin/env python3
"""Writes scenes/envmap: a ground plane and three spheres under an HDR environment map, the
scene for the environment-map figures of docs/results.md (issue 11).

sky.pfm is a 256x128 lat-long map in Mitsuba's convention (local +y up, top row looking
up): a blue gradient sky, a brown ground below the horizon and a small bright sun (a disk
of 3 degrees radius at 35 degrees elevation, radiance 600), so that light sampling, BSDF
sampling and their MIS differ clearly. The scene is z-up: the light's to_world turns the
map's +y to +z. Spheres: diffuse, rough plastic (GGX 0.15) and rough gold (GGX 0.05).
Run from anywhere: python3 tools/make_envmap_scene.py
"""
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_materials_box import RADIUS, sphere  # noqa: E402  (the same UV sphere, radius 0.5)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "scenes", "envmap")
W, H = 256, 128
SUN_ELEV, SUN_AZ, SUN_RADIUS, SUN_L = math.radians(35), math.radians(60), math.radians(3), 600.0
SPHERES = {"sphere_diffuse": (-1.2, 0.3), "sphere_plastic": (0.0, -0.2), "sphere_gold": (1.2, 0.3)}


def local_dir(u, v):
    """Mitsuba's envmap: phi = 2 pi u, theta = pi v from +y; d = (sin phi sin t, cos t, -cos phi sin t)."""
    phi, th = 2 * math.pi * u, math.pi * v
    return (math.sin(phi) * math.sin(th), math.cos(th), -math.cos(phi) * math.sin(th))


def sky(d):
    # The sun's direction in the map's frame (y up).
    s = (math.sin(SUN_AZ) * math.cos(SUN_ELEV), math.sin(SUN_ELEV), -math.cos(SUN_AZ) * math.cos(SUN_ELEV))
    if sum(a * b for a, b in zip(d, s)) >= math.cos(SUN_RADIUS):
        return (SUN_L, SUN_L * 0.9, SUN_L * 0.75)
    if d[1] < 0:
        return (0.15, 0.12, 0.09)
    k = 0.4 + 0.6 * d[1]
    return (0.35 * (1.2 - k), 0.55 * (1.1 - 0.5 * k), 1.0 * k)


def write_pfm(path):
    rows = []
    for y in range(H):  # row 0 at the top
        row = []
        for x in range(W):
            row.extend(sky(local_dir((x + 0.5) / W, (y + 0.5) / H)))
        rows.append(row)
    with open(path, "wb") as fh:
        fh.write(b"PF\n%d %d\n-1.0\n" % (W, H))
        for row in reversed(rows):  # PFM stores the bottom row first
            fh.write(struct.pack("<%df" % len(row), *row))


def main():
    os.makedirs(OUT, exist_ok=True)
    write_pfm(os.path.join(OUT, "sky.pfm"))
    lines = ["# Ground and spheres for scenes/envmap (tools/make_envmap_scene.py)", "mtllib envmap.mtl"]
    body = []
    g = 4.0
    lines += ["v %g %g 0" % p for p in [(-g, -g), (g, -g), (g, g), (-g, g)]]
    body += ["o ground", "usemtl ground", "f 1 2 3", "f 1 3 4"]
    base = 5
    for name, (x, y) in SPHERES.items():
        v, n, f = sphere((x, y, RADIUS + 1e-3), base)
        lines += ["v %.6f %.6f %.6f" % p for p in v]
        lines += ["vn %.6f %.6f %.6f" % p for p in n]
        body += ["o " + name, "usemtl " + name]
        body += ["f %d//%d %d//%d %d//%d" % (a, a - 4, b, b - 4, c, c - 4) for a, b, c in f]
        base += len(v)
    with open(os.path.join(OUT, "envmap.obj"), "w") as fh:
        fh.write("\n".join(lines + body) + "\n")
    with open(os.path.join(OUT, "envmap.mtl"), "w") as fh:
        fh.write("# Placeholders: envmap.json gives the spheres their BSDFs\n")
        fh.write("newmtl ground\nKd 0.5 0.5 0.5\n")
        for name in SPHERES:
            fh.write("newmtl %s\nKd 0.7 0.7 0.7\n" % name)
    scene = {
        "camera": {"eye": [0, -5.5, 1.6], "target": [0, 0, 0.45], "up": [0, 0, 1], "fov_y": 35.0,
                   "width": 320, "height": 180},
        "meshes": [{"obj": "envmap.obj"}],
        "materials": {
            "sphere_plastic": {"type": "roughplastic", "diffuse_reflectance": [0.1, 0.25, 0.6], "alpha": 0.15,
                               "distribution": "ggx"},
            "sphere_gold": {"type": "roughconductor", "material": "Au", "alpha": 0.05, "distribution": "ggx"},
        },
        "lights": [{"type": "environment", "map": "sky.pfm", "scale": 1.0,
                    "to_world": [[1, 0, 0], [0, 0, -1], [0, 1, 0]]}],
        "render": {"integrator": "lightcuts", "vpls": 20000, "max-cut": 100, "compensate": True},
    }
    with open(os.path.join(OUT, "envmap.json"), "w") as fh:
        json.dump(scene, fh, indent=2)
        fh.write("\n")


if __name__ == "__main__":
    main()
