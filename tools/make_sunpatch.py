#!/usr/bin/env python3
"""Generate the bundled 'sunpatch' scene: a room lit only by bounced sunlight.
Sun and sky enter a closed L-shaped room through one small window onto a patch of floor (a
red rug) that a partition wall hides from the camera, so everything the camera sees is lit
by light that has bounced at least once, mostly off the sunlit rug: the case many-light
methods are for. Writes sunpatch.json/.obj/.mtl and README.md.
Conventions as tools/make_blinds.py (whose mesh, closure and ray helpers this reuses): +Z up,
metres, triangles only, CCW front faces, room surfaces face into the room, no Ke.
Usage: python3 tools/make_sunpatch.py [--out DIR]     (default: <repo>/scenes/sunpatch)
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_blinds as mb  # noqa: E402
from make_blinds import Mesh, grid_rects, need, open_edges  # noqa: E402

RX, RY, RZ = 6.0, 4.0, 2.8            # room interior
WALL_T = 0.2                          # window wall = slab x in [RX, RX+WALL_T]
WY0, WY1, WZ0, WZ1 = 0.6, 1.8, 0.9, 2.1   # window opening in the x = RX wall (1.2 m x 1.2 m)
PX0, PX1, PY1 = 3.4, 3.6, 2.8         # partition wall: x 3.4..3.6, y 0..2.8, full height
SUN_ELEV, SUN_AZIM = 40.0, 20.0       # deg; azimuth from -x towards +y
SUN_E, SKY_L = [20.0, 19.0, 17.0], [0.6, 0.75, 1.0]
CAM = dict(eye=[0.4, 0.5, 1.5], target=[3.5, 3.6, 1.0], up=[0.0, 0.0, 1.0], fov_y=65.0, width=256, height=256)
MATERIALS = [
    ("wall", (0.75, 0.73, 0.70)), ("floor", (0.50, 0.40, 0.30)), ("ceiling", (0.85, 0.85, 0.85)),
    ("rug", (0.75, 0.30, 0.15)), ("wood", (0.55, 0.38, 0.24)), ("fabric", (0.25, 0.35, 0.55)),
]


def build_room(m):
    ys, zs, xs = [0.0, WY0, WY1, RY], [0.0, WZ0, WZ1, RZ], [0.0, RX]
    xo = RX + WALL_T
    m.group("room_floor", "floor"); m.part = "floor"; grid_rects(m, 2, 0.0, xs, ys, +1)
    m.group("room_ceiling", "ceiling"); m.part = "ceiling"; grid_rects(m, 2, RZ, xs, ys, -1)
    m.group("room_walls", "wall"); m.part = "walls"
    grid_rects(m, 1, 0.0, xs, zs, +1)                       # y = 0, faces +y
    grid_rects(m, 1, RY, xs, zs, -1)                        # y = RY, faces -y
    grid_rects(m, 0, 0.0, ys, zs, +1)                       # x = 0, faces +x
    m.group("window_wall", "wall")
    m.part = "inner"; grid_rects(m, 0, RX, ys, zs, -1, skip=(1, 1))   # room side, hole in the middle cell
    m.part = "reveal"
    m.rect(2, WZ0, (RX, WY0), (xo, WY1), +1); m.rect(2, WZ1, (RX, WY0), (xo, WY1), -1)
    m.rect(1, WY0, (RX, WZ0), (xo, WZ1), +1); m.rect(1, WY1, (RX, WZ0), (xo, WZ1), -1)
    m.part = "slab"
    grid_rects(m, 0, xo, ys, zs, +1, skip=(1, 1))
    grid_rects(m, 1, 0.0, [RX, xo], zs, -1); grid_rects(m, 1, RY, [RX, xo], zs, +1)
    grid_rects(m, 2, 0.0, [RX, xo], ys, -1); grid_rects(m, 2, RZ, [RX, xo], ys, +1)


def build_inside(m):
    m.group("partition", "wall")                            # hides the sunlit patch from the camera
    m.box((PX0, 0.0, 0.0), (PX1, PY1, RZ))
    m.group("rug", "rug")                                   # where the sun lands
    m.box((3.8, 0.8, 0.0), (5.6, 2.7, 0.01))
    m.group("table", "wood")
    x0, x1, y0, y1, h = 1.2, 2.2, 1.7, 2.5, 0.74
    m.box((x0, y0, h - 0.04), (x1, y1, h))
    for lx in (x0 + 0.05, x1 - 0.10):
        for ly in (y0 + 0.05, y1 - 0.10):
            m.box((lx, ly, 0.0), (lx + 0.05, ly + 0.05, h - 0.04))
    m.group("sofa", "fabric")                               # against the back wall y = RY
    m.box((0.3, 3.1, 0.0), (2.3, 3.95, 0.42)); m.box((0.3, 3.75, 0.42), (2.3, 3.95, 0.85))
    m.group("cabinet", "wood")                              # in the far part, seen through the opening
    m.box((4.6, 3.45, 0.0), (5.8, 3.95, 0.9))


def check(m):
    by_part, total = mb.parts(m), sum(len(ts) for _, _, ts in m.groups)
    cav = [t for p in ("floor", "ceiling", "walls", "inner", "reveal") for t in by_part[p]]
    rim = open_edges(m, cav)
    need(len(rim) == 4 and all(m.verts[v][0] == round(RX + WALL_T, 6) for e in rim for v in e),
         "room is open somewhere other than the window: %s" % rim)
    mb.check_solids(m, [by_part["inner"] + by_part["reveal"] + by_part["slab"]] +
                    [ts for p, ts in by_part.items() if p.startswith("box")])
    e = CAM["eye"]
    need(0 < e[0] < PX0 and 0 < e[1] < RY and 0 < e[2] < RZ, "camera outside the near part of the room")
    for lo, hi in m.boxes:
        need(not all(lo[k] <= e[k] <= hi[k] for k in range(3)), "camera inside furniture")
    return total, [(name, len(ts)) for name, _, ts in m.groups]


def sun_study(m, sun, n=60):
    """Sun rays on a grid over the outer window opening: what they hit first (a miss would be a
    leak), and what share of the sunlit points the camera sees."""
    bvh, tris = mb.accel(m)
    names = [g[0] for g in m.groups]
    hits, lit = {}, []
    for i in range(n):
        for k in range(n):
            p = (RX + WALL_T, WY0 + (i + 0.5) / n * (WY1 - WY0), WZ0 + (k + 0.5) / n * (WZ1 - WZ0))
            o = (p[0] - 0.5 * sun[0], p[1] - 0.5 * sun[1], p[2] - 0.5 * sun[2])
            t, tri = mb.trace(bvh, tris, o, sun)
            need(tri is not None, "sun ray through the window escaped the room: leak")
            hits[names[tris[tri][3]]] = hits.get(names[tris[tri][3]], 0) + 1
            lit.append(tuple(o[j] + t * sun[j] for j in range(3)))
    seen = sum(mb.camera_sees(q, (bvh, tris), CAM, eps=1e-3) for q in lit)
    return {k: v / n / n for k, v in sorted(hits.items())}, seen / len(lit), lit


def write(out, m, sun, total, counts, fr, seen, lit):
    os.makedirs(out, exist_ok=True)
    mb.write_obj(out, "sunpatch", "tools/make_sunpatch.py", m, total)
    with open(os.path.join(out, "sunpatch.mtl"), "w", newline="\n") as f:
        f.write("# sunpatch scene materials (Lambertian). No emitters.\n")
        for name, kd in MATERIALS:
            f.write("\nnewmtl %s\nKd %s\n" % (name, " ".join("%.3f" % c for c in kd)))
    d = json.dumps
    xo = RX + WALL_T
    with open(os.path.join(out, "sunpatch.json"), "w", newline="\n") as f:
        f.write('{\n  "camera": %s,\n  "meshes": [%s],\n  "lights": [\n    %s,\n    %s\n  ],\n'
                '  "portals": [%s],\n  "render": %s\n}\n' % (
                    d(CAM), d({"obj": "sunpatch.obj"}),
                    d({"type": "directional", "direction": sun, "irradiance": SUN_E}),
                    d({"type": "environment", "radiance": SKY_L}),
                    d({"corners": [[xo, WY0, WZ0], [xo, WY0, WZ1], [xo, WY1, WZ1], [xo, WY1, WZ0]]}),
                    d(RENDER)))
    xs, ys = [p[0] for p in lit], [p[1] for p in lit]
    with open(os.path.join(out, "README.md"), "w", newline="\n") as f:
        f.write(README % dict(total=total, rows="\n".join("| %s | %d |" % c for c in counts), sun=sun,
                              elev=SUN_ELEV, azim=SUN_AZIM, E=SUN_E, L=SKY_L, seen=100 * seen,
                              hits=", ".join("%s %.1f%%" % (k, 100 * v) for k, v in fr.items()),
                              patch="x %.2f..%.2f m, y %.2f..%.2f m" % (min(xs), max(xs), min(ys), max(ys)),
                              render=d(RENDER), **CAM))


# The scene's default settings for progressive lightcuts (docs/results.md, issue 10).
RENDER = {"integrator": "lightcuts", "vpls": 20000, "max-cut": 50, "spp": 1, "direct": "vpl", "compensate": True,
          "compensation-cut": 10}

README = """# sunpatch: a room lit by bounced sunlight

Sun and sky reach a closed L-shaped room only through one small window, onto a red rug that a
partition wall hides from the camera. Everything the camera sees is lit by light that has
bounced at least once, most of it off the sunlit rug: the kind of interior that many-light
methods (lightcuts over VPLs) are for. Generated by `python3 tools/make_sunpatch.py`
(deterministic); do not edit the files by hand.

## Conventions
As `scenes/blinds`: right-handed, +Z up, metres, triangles only, flat shading, CCW front faces;
room surfaces face into the room, furniture and the partition are closed outward-facing boxes.
No `Ke`: light comes only from the directional sun (irradiance %(E)s) and the uniform sky
(radiance %(L)s). The room is closed (checked at generation), so light enters only through the
window.

## Dimensions
- Room interior x 0..6, y 0..4, z 0..2.8. The window wall x = 6 is a slab 0.2 m thick with an
  opening y 0.6..1.8, z 0.9..2.1 (1.2 m x 1.2 m).
- Partition wall x 3.4..3.6, y 0..2.8, full height: the near part (x < 3.4, the camera's) and
  the far part (the window's) meet through a 1.2 m opening at y 2.8..4.
- Rug (x 3.8..5.6, y 0.8..2.7, 1 cm), table and sofa in the near part, a cabinet in the far part.
- Portal: the window's outer opening (x = 6.2, facing into the room).

## Light
- Sun direction %(sun)s (elevation %(elev)s deg, azimuth %(azim)s deg).
- Where the sun through the window lands first: %(hits)s; the sunlit patch spans %(patch)s.
- Share of the sunlit points that the camera sees directly: %(seen).1f%% (checked below 1%%).

## Camera and render defaults
Eye %(eye)s, target %(target)s, vertical field of view %(fov_y)s deg, %(width)sx%(height)s.
The scene's `render` block: `%(render)s`.

## Triangles (%(total)d)
| group | triangles |
| --- | --- |
%(rows)s
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--out", default=os.path.join(root, "scenes", "sunpatch"))
    args = ap.parse_args()
    el, az = math.radians(SUN_ELEV), math.radians(SUN_AZIM)
    sun = [round(c, 6) + 0.0 for c in (-math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), -math.sin(el))]
    m = Mesh()
    build_room(m); build_inside(m)
    total, counts = check(m)
    fr, seen, lit = sun_study(m, sun)
    need(fr.get("rug", 0) > 0.7, "the sun must land on the rug: %s" % fr)
    need(seen < 0.01, "the camera must not see the sunlit patch (%.1f%% seen)" % (100 * seen))
    write(args.out, m, sun, total, counts, fr, seen, lit)
    print("sunpatch: %d triangles, sun on %s, %.1f%% of the sunlit patch seen" % (total, fr, 100 * seen))


if __name__ == "__main__":
    main()
