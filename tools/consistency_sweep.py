#!/usr/bin/python3
"""Lightcuts against the path tracer on combinations of lights and materials.

Usage: consistency_sweep.py [--plc PATH] [--out DIR] [--time T] [--seeds K] [--first-seed S] [--size N] [NAME ...]

Each configuration is the bundled Cornell box (scenes/cornell-box) with the two spheres of
scenes/cornell-materials, its materials replaced by name (the walls' MTL names white, red,
green; sphere_left, sphere_right; `pane`, where given, a window pane just outside the open
front) and its light chosen from area, point, spot, directional with a disk and uniform sky,
each with or without a portal on the box's open front. The scenes
carry no render block: lightcuts runs with plc's defaults, as a user's scene would.

For each configuration, K seeds of T seconds of `plc render --integrator path` and of
`--integrator lightcuts` (N x N pixels, PFM). Printed per configuration: the image means'
ratio lightcuts / path tracer and its z (the seeds' spread), and over 6 x 6 blocks the number
with |z| > 3 and the worst block. With K seeds z follows a t distribution of K - 1 degrees of
freedom per side, so with K = 4 a block in 36 above 3 is common; rerun what stands out with
more seeds. Both integrators are unbiased where both can render the light (see the notes
printed beside configurations whose light one of them cannot carry).
"""
import argparse
import json
import math
import os
import subprocess
import sys

from bias_check import blocks as bias_check_blocks, read_pfm  # tools/, beside this file

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BOX = os.path.join(ROOT, "scenes", "cornell-box", "cornell_diffuse_area.obj")
SPHERES = os.path.join(ROOT, "scenes", "cornell-materials", "spheres.obj")
CAMERA = {"eye": [-0.0439815, -4.12529, 0.222539], "target": [-0.03709525, -3.126785, 0.1683229],
          "up": [0.000373896, 0.0542148, 0.998529], "fov_y": 45.0}
FRONT = [[-1.27029, -1.25549, -1.28002], [-1.27029, -1.25549, 1.28002], [1.28975, -1.25549, 1.28002],
         [1.28975, -1.25549, -1.28002]]  # the open front, its normal into the box

MATERIALS = {
    "diff": {"type": "diffuse", "reflectance": [0.7, 0.7, 0.7]},
    "os": {"type": "diffuse", "reflectance": [0.7, 0.7, 0.7], "twosided": False},
    "rdiff": {"type": "roughdiffuse", "reflectance": [0.7, 0.6, 0.5], "alpha": 0.5},
    "mask": {"type": "diffuse", "reflectance": [0.8, 0.8, 0.2], "opacity": 0.5},
    "rp05": {"type": "roughplastic", "diffuse_reflectance": [0.5, 0.3, 0.2], "alpha": 0.05, "distribution": "ggx"},
    "rp2": {"type": "roughplastic", "diffuse_reflectance": [0.3, 0.5, 0.2], "alpha": 0.2},
    "rp5": {"type": "roughplastic", "diffuse_reflectance": [0.6, 0.6, 0.6], "alpha": 0.5, "distribution": "ggx"},
    "pl": {"type": "plastic", "diffuse_reflectance": [0.4, 0.4, 0.6]},
    "plnl": {"type": "plastic", "diffuse_reflectance": [0.4, 0.4, 0.6], "nonlinear": True},
    "rc1": {"type": "roughconductor", "material": "Au", "alpha": 0.1},
    "rc3": {"type": "roughconductor", "material": "Cu", "alpha": 0.3, "distribution": "ggx"},
    "rcan": {"type": "roughconductor", "material": "Al", "alpha_u": 0.05, "alpha_v": 0.3},
    "cond": {"type": "conductor", "material": "Ag"},
    "rc002": {"type": "roughconductor", "material": "Ag", "alpha": 0.02},
    "glass": {"type": "dielectric"},
    "rglass": {"type": "roughdielectric", "alpha": 0.15, "distribution": "ggx"},
    "thin": {"type": "thindielectric"},
    "phong": {"type": "phong", "kd": [0.4, 0.4, 0.4], "ks": [0.4, 0.4, 0.4], "ns": 30},
    "phong2": {"type": "phong", "kd": [0.1, 0.1, 0.1], "ks": [0.8, 0.8, 0.8], "ns": 300},
}
POINT = {"type": "point", "position": [0.3, -0.2, 0.9], "intensity": [6, 6, 6]}
LIGHTS = {  # name: (lights, portals, the box's own area light off)
    "area": ([], None, False),
    "area+point": ([dict(POINT, intensity=[3, 3, 3])], None, False),
    "point": ([POINT], None, True),
    "spot": ([{"type": "spot", "position": [0.0, 0.0, 1.2], "target": [0.3, 0.2, -1.28],
               "intensity": [15, 15, 15], "cutoff_angle": 35}], None, True),
    "sky": ([{"type": "environment", "radiance": [1.5, 1.5, 1.8]}], None, True),
    "sky+portal": ([{"type": "environment", "radiance": [1.5, 1.5, 1.8]}], [FRONT], True),
    "sun": ([{"type": "directional", "direction": [0.3, 0.8, -0.5], "irradiance": [4, 4, 4],
              "angular_radius": 2}], None, True),
    "sun+portal": ([{"type": "directional", "direction": [0.3, 0.8, -0.5], "irradiance": [4, 4, 4],
                     "angular_radius": 2}], [FRONT], True),
}
# name, light, {material slot: material}, note (where the two integrators differ by design)
CONFIGS = [
    ("c01", "area", {"white": "rp05", "sphere_left": "rc1", "sphere_right": "glass"}, ""),
    ("c02", "area", {"white": "rp2", "red": "phong", "green": "rc3", "sphere_left": "rglass", "sphere_right": "rp05"}, ""),
    ("c03", "point", {"white": "rp5", "sphere_left": "rcan", "sphere_right": "pl"}, ""),
    ("c04", "spot", {"white": "diff", "sphere_left": "diff", "sphere_right": "rglass", "red": "rp05"}, ""),
    ("c05", "sky", {"white": "rp2", "sphere_left": "rc1", "sphere_right": "thin"}, ""),
    ("c06", "sky+portal", {"white": "diff", "sphere_left": "rp05", "sphere_right": "rglass", "green": "phong2"}, ""),
    ("c07", "sun", {"white": "rp05", "sphere_left": "glass", "sphere_right": "rc3"}, ""),
    ("c08", "sun+portal", {"white": "rp2", "sphere_left": "rcan", "sphere_right": "plnl"}, ""),
    ("c09", "area+point", {"white": "phong2", "sphere_left": "rglass", "sphere_right": "mask"}, ""),
    ("c10", "area", {"white": "rdiff", "red": "plnl", "sphere_left": "phong2", "sphere_right": "rcan"}, ""),
    ("c11", "point", {"white": "rp05", "sphere_left": "rglass", "sphere_right": "thin", "green": "rc1"}, ""),
    ("c12", "sky+portal", {"white": "rp5", "sphere_left": "cond", "sphere_right": "rc1", "red": "diff"}, ""),
    ("c13", "area", {"white": "os", "sphere_left": "mask", "sphere_right": "rp2", "green": "rglass"}, ""),
    ("c14", "spot", {"white": "rp05", "sphere_left": "plnl", "sphere_right": "phong", "green": "rcan"}, ""),
    ("c15", "sun", {"white": "phong", "sphere_left": "rp2", "sphere_right": "rglass", "red": "rc3"}, ""),
    ("c16", "area", {"white": "rc3", "sphere_left": "rp05", "sphere_right": "rdiff"}, ""),
    ("x01", "spot", {"white": "diff", "sphere_left": "cond", "sphere_right": "diff", "red": "diff"},
     "a spot's caustic off a mirror: neither renders it, but lightcuts' VPLs carry the light it sends on (expect lightcuts higher)"),
    ("x02", "sky+portal", {"white": "rp5", "sphere_left": "cond", "sphere_right": "rc1", "red": "rglass"},
     "sky through a glass wall beside the portal: the VPLs carry light through portals only (expect lightcuts lower)"),
    ("x04", "area", {"white": "diff", "sphere_left": "cond", "sphere_right": "diff", "red": "diff"},
     "x01's mirror under the area light, whose caustic both integrators carry (the path tracer by BSDF samples that reach the emitter)"),
    ("x05", "sky+portal", {"pane": "thin", "white": "rp2", "sphere_left": "rc1", "sphere_right": "diff"}, ""),
    ("x06", "sun+portal", {"pane": "thin", "white": "diff", "sphere_left": "glass", "sphere_right": "rp05"}, ""),
    ("x07", "sky+portal", {"pane": "rglass", "white": "diff", "sphere_left": "rc3", "sphere_right": "diff"}, ""),
    ("x03", "spot", {"white": "diff", "sphere_left": "rc002", "sphere_right": "diff", "red": "diff"},
     "x01 with the mirror of roughness 0.02: both render the caustic, by light samples at the sphere"),
]


def block_means(path, blocks=6):
    """The 6 x 6 block means (bias_check.py's blocks, of size // 6 pixels) and the image mean."""
    w, h, px = read_pfm(path)
    return bias_check_blocks(w, h, px, max(1, min(w, h) // blocks)), sum(px) / (w * h)


def mean_and_var(values):
    m = sum(values) / len(values)
    return m, sum((v - m) ** 2 for v in values) / (len(values) - 1) / len(values)


def write_pane(path):
    """A window pane (material `pane`) just outside the box's open front, a little larger."""
    y = FRONT[0][1] - 0.05
    with open(path, "w") as f:
        f.write("# consistency_sweep.py: a pane before the open front\n")
        for x, z in ((-1.4, -1.4), (1.42, -1.4), (1.42, 1.4), (-1.4, 1.4)):
            f.write(f"v {x} {y} {z}\n")
        f.write("f 1 2 3\nf 1 3 4\n")


def write_scene(path, light, slots, size):
    lights, portals, area_off = LIGHTS[light]
    materials = {slot: dict(MATERIALS[m]) for slot, m in slots.items()}
    if area_off:
        materials["light"] = {"type": "diffuse", "reflectance": [0, 0, 0], "emission": [0, 0, 0]}
    meshes = [{"obj": BOX}, {"obj": SPHERES}]
    if "pane" in slots:
        pane = os.path.splitext(path)[0] + "_pane.obj"
        write_pane(pane)
        meshes.append({"obj": pane, "material": "pane"})
    scene = {"camera": dict(CAMERA, width=size, height=size), "meshes": meshes,
             "materials": materials, "lights": lights}
    if portals:
        scene["portals"] = [{"corners": p} for p in portals]
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--plc", default=os.path.join(ROOT, "build", "plc"))
    ap.add_argument("--out", default="/tmp/plc-consistency")
    ap.add_argument("--time", type=float, default=6.0)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--first-seed", type=int, default=1, help="seeds S to S + K - 1 (times 7919)")
    ap.add_argument("--size", type=int, default=48)
    ap.add_argument("names", nargs="*")
    a = ap.parse_args()
    if a.seeds < 2:
        sys.exit("consistency_sweep.py: --seeds must be at least 2")
    os.makedirs(a.out, exist_ok=True)
    for name, light, slots, note in CONFIGS:
        if a.names and name not in a.names:
            continue
        scene = os.path.join(a.out, name + ".json")
        write_scene(scene, light, slots, a.size)
        res = {}
        for integ in ("path", "lightcuts"):
            res[integ] = []
            for s in range(a.first_seed, a.first_seed + a.seeds):
                img = os.path.join(a.out, f"{name}_{integ}_{s}.pfm")
                subprocess.run([a.plc, "render", scene, "--integrator", integ, "--time", str(a.time), "--seed",
                                str(7919 * s), "-q", "-o", img], check=True, stderr=subprocess.DEVNULL)
                res[integ].append(block_means(img))
        ml, vl = mean_and_var([r[1] for r in res["lightcuts"]])
        mp, vp = mean_and_var([r[1] for r in res["path"]])
        z = (ml - mp) / math.sqrt(vl + vp + 1e-30)
        zs = []
        for k in range(len(res["path"][0][0])):
            bl, vbl = mean_and_var([r[0][k] for r in res["lightcuts"]])
            bp, vbp = mean_and_var([r[0][k] for r in res["path"]])
            if bp > 1e-4:
                zs.append(((bl - bp) / math.sqrt(vbl + vbp + 1e-30), bl / bp))
        zs.sort(key=lambda t: -abs(t[0]))
        over = sum(1 for t in zs if abs(t[0]) > 3)
        desc = light + " " + " ".join(f"{k}={v}" for k, v in slots.items())
        print(f"{name} ({desc}): lightcuts / path {ml / mp:.4f} (z {z:+.1f}); blocks |z| > 3: {over}/{len(zs)}, "
              f"worst z {zs[0][0]:+.1f} (ratio {zs[0][1]:.3f})" + (f"  [{note}]" if note else ""), flush=True)


if __name__ == "__main__":
    main()
