#!/usr/bin/env python3
"""Writes scenes/cornell-materials: the bundled Cornell box (scenes/cornell-box, referenced,
not copied) with two spheres on the floor, for the materials of docs/materials.md.

The spheres are UV spheres with vertex normals (smooth shading), their own materials
`sphere_left` and `sphere_right` in spheres.mtl (grey diffuse there); the scene's JSON
"materials" block makes the left one a silver mirror and the right one glass, and tests
swap in the other BSDFs by name. Run from anywhere: python3 tools/make_materials_box.py
"""
import json
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "scenes", "cornell-materials")
FLOOR_Z = -1.28002
RADIUS = 0.5
CENTERS = {"sphere_left": (-0.55, 0.35, FLOOR_Z + RADIUS + 1e-3), "sphere_right": (0.6, -0.35, FLOOR_Z + RADIUS + 1e-3)}
RINGS, SEGMENTS = 24, 48


def sphere(center, base):
    """Vertices, normals and faces (1-based from `base`) of a UV sphere, counter-clockwise from outside."""
    cx, cy, cz = center
    verts, norms, faces = [], [], []
    for i in range(RINGS + 1):
        th = math.pi * i / RINGS
        for j in range(SEGMENTS):
            ph = 2 * math.pi * j / SEGMENTS
            n = (math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th))
            norms.append(n)
            verts.append((cx + RADIUS * n[0], cy + RADIUS * n[1], cz + RADIUS * n[2]))
    idx = lambda i, j: base + i * SEGMENTS + (j % SEGMENTS)
    for i in range(RINGS):
        for j in range(SEGMENTS):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            if i > 0:
                faces.append((a, b, d))
            if i < RINGS - 1:
                faces.append((d, b, c))
    return verts, norms, faces


def main():
    os.makedirs(OUT, exist_ok=True)
    lines = ["# Two UV spheres for scenes/cornell-materials (tools/make_materials_box.py)", "mtllib spheres.mtl"]
    body, base = [], 1
    for name, center in CENTERS.items():
        v, n, f = sphere(center, base)
        lines += ["v %.6f %.6f %.6f" % p for p in v]
        lines += ["vn %.6f %.6f %.6f" % p for p in n]
        body += ["o " + name, "usemtl " + name] + ["f %d//%d %d//%d %d//%d" % (a, a, b, b, c, c) for a, b, c in f]
        base += len(v)
    with open(os.path.join(OUT, "spheres.obj"), "w") as fh:
        fh.write("\n".join(lines + body) + "\n")
    with open(os.path.join(OUT, "spheres.mtl"), "w") as fh:
        fh.write("# Placeholders: cornell-materials.json gives the spheres their BSDFs\n")
        for name in CENTERS:
            fh.write("newmtl %s\nKd 0.5 0.5 0.5\n" % name)
    scene = {
        "camera": {"eye": [-0.0439815, -4.12529, 0.222539], "target": [-0.03709525, -3.126785, 0.1683229],
                   "up": [0.000373896, 0.0542148, 0.998529], "fov_y": 45.0, "width": 256, "height": 256},
        "meshes": [{"obj": "../cornell-box/cornell_diffuse_area.obj"}, {"obj": "spheres.obj"}],
        "materials": {
            "sphere_left": {"type": "conductor", "material": "Ag"},
            "sphere_right": {"type": "dielectric", "int_ior": "bk7"},
        },
        "lights": [],
        "render": {"integrator": "lightcuts", "spp": 4, "vpls": 20000, "max-cut": 100, "direct": "sample",
                   "cut-samples": 1, "compensate": True, "compensation-cut": 10},
    }
    with open(os.path.join(OUT, "cornell-materials.json"), "w") as fh:
        json.dump(scene, fh, indent=2)
        fh.write("\n")


if __name__ == "__main__":
    main()
