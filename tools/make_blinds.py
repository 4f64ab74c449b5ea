#!/usr/bin/env python3
"""Generate the bundled 'blinds' scene (after Progressive Lightcuts, Davidovic et al. 2012, Fig. 1).

A closed room lit only by a sun and a uniform sky through one window with venetian
blinds, so nearly all light inside is indirect. Writes blinds.json/.obj/.mtl and README.md.

Conventions: right-handed, +Z up, metres; triangles only; front face = CCW winding,
normal = normalize(cross(v1-v0, v2-v0)); room surfaces face into the room; no Ke.
Standard library only; output is byte-for-byte deterministic (no randomness, fixed
number formatting, vertices rounded to 1e-6 m and shared so coincident edges match).

Usage: python3 tools/make_blinds.py [--out DIR]     (default: <repo>/scenes/blinds)
"""
import argparse
import json
import math
import os

# ---------------------------------------------------------------- dimensions (m)
RX, RY, RZ = 5.0, 4.0, 2.8            # room interior: x in [0,RX], y in [0,RY], z in [0,RZ]
WALL_T = 0.2                          # window wall = slab y in [RY, RY+WALL_T]
WX0, WX1, WZ0, WZ1 = 1.3, 3.7, 0.8, 2.4   # window opening (2.4 m wide, 1.6 m tall, sill 0.8)
SLAT_N, SLAT_W, SLAT_T = 40, 0.025, 0.002  # 40 slats, 25 mm deep, 2 mm thick
SLAT_SAG, SLAT_TILT = 0.0015, 35.0    # 1.5 mm crown; tilt (deg), room-side edge raised
SLAT_SEGS, SLAT_XSEGS = 8, 6          # arc segments across depth; pieces along the width
SLAT_X0, SLAT_X1 = WX0 + 0.02, WX1 - 0.02  # 2 cm clearance to the reveal sides
SLAT_Y = RY + WALL_T / 2              # blinds hang in the middle of the reveal
SLAT_TOP, SLAT_PITCH = 2.31, 0.038    # centre height of the top slat, vertical spacing
SUN_ELEV, SUN_AZIM = 35.0, -15.0      # deg; azimuth measured from -y towards +x
SUN_E, SKY_L = [9.0, 8.5, 7.5], [0.6, 0.75, 1.0]
CAM = dict(eye=[1.0, 0.4, 1.5], target=[2.5, 4.0, 0.6], up=[0.0, 0.0, 1.0], fov_y=60.0,
           width=512, height=512)

RENDER = {"integrator": "lightcuts", "vpls": 20000, "max-cut": 50, "spp": 32, "cut-samples": 1,
          "direct": "sample", "compensate": True, "compensation-cut": 0, "compensation-samples": 3, "clamp": 0.3}
MATERIALS = [  # name, Kd, extra lines.  Only keys the loader accepts; no Ke anywhere.
    ("wall", (0.70, 0.68, 0.62), []), ("floor", (0.45, 0.30, 0.20), []),
    ("ceiling", (0.80, 0.80, 0.80), []),
    ("slat", (0.75, 0.75, 0.72), ["Ks 0.1 0.1 0.1", "Ns 20", "illum 2"]),
    ("cord", (0.70, 0.70, 0.66), []), ("wood", (0.55, 0.38, 0.24), []),
    ("fabric", (0.25, 0.35, 0.55), []), ("cardboard", (0.62, 0.48, 0.30), []),
    ("shelf", (0.60, 0.60, 0.56), []),
]


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def norm(a): n = math.sqrt(dot(a, a)); return (a[0] / n, a[1] / n, a[2] / n)


def need(cond, msg):
    """Self-check that also runs under python -O (unlike assert)."""
    if not cond:
        raise SystemExit("make_blinds: check failed: " + msg)


class Mesh:
    """Indexed triangles in named groups; each triangle carries a 'part' tag for the checks."""

    def __init__(self):
        self.verts, self.vmap, self.groups, self.part, self.boxes = [], {}, [], "", []

    def group(self, name, mtl):
        self.groups.append((name, mtl, []))

    def v(self, p):  # round first, so equal positions become the same vertex (exact shared edges)
        key = tuple(round(c, 6) + 0.0 for c in p)
        if key not in self.vmap:
            self.vmap[key] = len(self.verts)
            self.verts.append(key)
        return self.vmap[key]

    def quad(self, p0, p1, p2, p3, hint):
        """Planar quad given in cyclic order; winding flipped if needed so the normal agrees with hint."""
        if dot(cross(sub(p2, p0), sub(p3, p1)), hint) < 0:
            p1, p3 = p3, p1
        a, b, c, d = (self.v(p) for p in (p0, p1, p2, p3))
        self.groups[-1][2].extend([(a, b, c, self.part), (a, c, d, self.part)])

    def rect(self, axis, c, lo, hi, sign):
        """Axis-aligned rectangle in plane coord[axis] = c, spanning lo..hi in the other two axes."""
        u, w = [k for k in range(3) if k != axis]
        def P(a, b):
            p = [0.0] * 3; p[axis], p[u], p[w] = c, a, b; return tuple(p)
        hint = [0.0] * 3; hint[axis] = sign
        self.quad(P(lo[0], lo[1]), P(hi[0], lo[1]), P(hi[0], hi[1]), P(lo[0], hi[1]), hint)

    def box(self, lo, hi):
        """Closed box, outward faces; remembered for the camera-inside-furniture check."""
        self.part = "box%d" % len(self.boxes)
        self.boxes.append((lo, hi))
        for ax in range(3):
            u, w = [k for k in range(3) if k != ax]
            for c, s in ((lo[ax], -1), (hi[ax], 1)):
                self.rect(ax, c, (lo[u], lo[w]), (hi[u], hi[w]), s)


def grid_rects(m, axis, c, cuts_u, cuts_w, sign, skip=None):
    """Plane split on a grid so every edge meets its neighbour's edge vertex-for-vertex (no T-junctions)."""
    for i in range(len(cuts_u) - 1):
        for j in range(len(cuts_w) - 1):
            if (i, j) != skip:
                m.rect(axis, c, (cuts_u[i], cuts_w[j]), (cuts_u[i + 1], cuts_w[j + 1]), sign)


def build_room(m):
    xs, zs, ys = [0.0, WX0, WX1, RX], [0.0, WZ0, WZ1, RZ], [0.0, RY]
    yo = RY + WALL_T
    m.group("room_floor", "floor"); m.part = "floor"; grid_rects(m, 2, 0.0, xs, ys, +1)
    m.group("room_ceiling", "ceiling"); m.part = "ceiling"; grid_rects(m, 2, RZ, xs, ys, -1)
    m.group("room_walls", "wall"); m.part = "walls"
    grid_rects(m, 1, 0.0, xs, zs, +1)                       # back wall y=0, faces +y
    grid_rects(m, 0, 0.0, ys, zs, +1)                       # left wall x=0, faces +x
    grid_rects(m, 0, RX, ys, zs, -1)                        # right wall x=RX, faces -x
    m.group("window_wall", "wall")
    m.part = "inner"; grid_rects(m, 1, RY, xs, zs, -1, skip=(1, 1))   # room side, hole in middle cell
    m.part = "reveal"                                        # 4 faces of the hole, facing into it
    m.rect(2, WZ0, (WX0, RY), (WX1, yo), +1); m.rect(2, WZ1, (WX0, RY), (WX1, yo), -1)
    m.rect(0, WX0, (RY, WZ0), (yo, WZ1), +1); m.rect(0, WX1, (RY, WZ0), (yo, WZ1), -1)
    m.part = "slab"                                          # outside face + slab ends: closed slab
    grid_rects(m, 1, yo, xs, zs, +1, skip=(1, 1))
    grid_rects(m, 0, 0.0, [RY, yo], zs, -1); grid_rects(m, 0, RX, [RY, yo], zs, +1)
    grid_rects(m, 2, 0.0, xs, [RY, yo], -1); grid_rects(m, 2, RZ, xs, [RY, yo], +1)
    # No ground outside: light paths from the sun and sky start on a disk around the scene's
    # bounding sphere, and a large ground would make that disk (and the wasted paths) huge.


def slat_section():
    """Cross-section of a slat: (top, bottom) point lists in (u, v), u = horizontal towards the room."""
    R = (SLAT_W ** 2 / 4 + SLAT_SAG ** 2) / (2 * SLAT_SAG)   # circle through edges and crown
    phi0, cz = math.asin(SLAT_W / 2 / R), -(R - SLAT_SAG)
    ct, st = math.cos(math.radians(SLAT_TILT)), math.sin(math.radians(SLAT_TILT))
    out = []
    for r in (R + SLAT_T / 2, R - SLAT_T / 2):
        pts = []
        for i in range(SLAT_SEGS + 1):
            phi = -phi0 + 2 * phi0 * i / SLAT_SEGS
            u, v = r * math.sin(phi), cz + r * math.cos(phi)
            pts.append((u * ct - v * st, u * st + v * ct))   # tilt: +u (room side) goes up
        out.append(pts)
    return out


def build_blinds(m):
    top, bot = slat_section()
    xs = [SLAT_X0 + (SLAT_X1 - SLAT_X0) * j / SLAT_XSEGS for j in range(SLAT_XSEGS + 1)]
    m.group("blind_slats", "slat")
    for k in range(SLAT_N):
        zc = SLAT_TOP - k * SLAT_PITCH
        m.part = "slat%02d" % k
        W = lambda x, p: (x, SLAT_Y - p[0], zc + p[1])       # section (u,v) -> world; u runs to -y
        H = lambda a, b: (0.0, -(a[0] - b[0]), a[1] - b[1])  # section direction a-b as world hint
        mid = [((t[0] + b[0]) / 2, (t[1] + b[1]) / 2) for t, b in zip(top, bot)]
        for x0, x1 in zip(xs, xs[1:]):
            for i in range(SLAT_SEGS):
                m.quad(W(x0, top[i]), W(x1, top[i]), W(x1, top[i + 1]), W(x0, top[i + 1]), H(top[i], bot[i]))
                m.quad(W(x0, bot[i]), W(x1, bot[i]), W(x1, bot[i + 1]), W(x0, bot[i + 1]), H(bot[i], top[i]))
            for e, n in ((0, 1), (SLAT_SEGS, SLAT_SEGS - 1)):  # thin long edges
                m.quad(W(x0, top[e]), W(x1, top[e]), W(x1, bot[e]), W(x0, bot[e]), H(mid[e], mid[n]))
        for x, s in ((xs[0], -1.0), (xs[-1], 1.0)):            # end caps
            for i in range(SLAT_SEGS):
                m.quad(W(x, top[i]), W(x, top[i + 1]), W(x, bot[i + 1]), W(x, bot[i]), (s, 0.0, 0.0))
    zr = WZ1 - 0.005                                           # head rail just below the reveal top
    m.group("blind_cords", "cord")                             # 3 ladders, front + back string each
    for x in (WX0 + 0.35, (WX0 + WX1) / 2, WX1 - 0.35):
        for y in (SLAT_Y - 0.0135, SLAT_Y + 0.0135):
            m.box((x - 0.0015, y - 0.0015, WZ0 + 0.01), (x + 0.0015, y + 0.0015, zr - 0.05))
    m.group("blind_headrail", "slat")
    m.box((WX0 + 0.01, SLAT_Y - 0.025, zr - 0.05), (WX1 - 0.01, SLAT_Y + 0.025, zr))


def build_furniture(m):
    m.group("table", "wood")                                   # in the sun patch: stripes + shadow
    x0, x1, y0, y1, h = 2.0, 3.2, 1.6, 2.4, 0.76
    m.box((x0, y0, h - 0.04), (x1, y1, h))
    for lx in (x0 + 0.05, x1 - 0.10):
        for ly in (y0 + 0.05, y1 - 0.10):
            m.box((lx, ly, 0.0), (lx + 0.05, ly + 0.05, h - 0.04))
    m.group("sofa", "fabric")                                  # against the right wall, facing -x
    m.box((4.05, 0.6, 0.0), (4.95, 2.6, 0.42))
    m.box((4.75, 0.8, 0.42), (4.95, 2.4, 0.85))
    m.box((4.05, 0.6, 0.42), (4.95, 0.8, 0.62)); m.box((4.05, 2.4, 0.42), (4.95, 2.6, 0.62))
    m.group("boxes", "cardboard")                              # stacked boxes left of the window
    m.box((0.6, 3.3, 0.0), (1.1, 3.8, 0.5)); m.box((0.7, 3.4, 0.5), (1.0, 3.7, 0.8))
    m.group("shelf", "shelf")                                  # bookshelf right of the window
    sx0, sx1, sy0, sy1 = 3.95, 4.9, 3.62, 3.97
    m.box((sx0, sy0, 0.0), (sx0 + 0.02, sy1, 1.8)); m.box((sx1 - 0.02, sy0, 0.0), (sx1, sy1, 1.8))
    for z in (0.05, 0.5, 0.95, 1.4, 1.78):
        m.box((sx0 + 0.02, sy0, z), (sx1 - 0.02, sy1, z + 0.02))


# ---------------------------------------------------------------- checks and sun tracing
def open_edges(m, tris):
    """Directed-edge test: consistent winding means each edge appears once each way.
    Returns the boundary (unpaired) edges; raises on a repeated directed edge."""
    seen = set()
    for a, b, c in tris:
        for e in ((a, b), (b, c), (c, a)):
            need(e not in seen, "edge used twice with the same direction: %s" % (e,))
            seen.add(e)
    return [e for e in seen if (e[1], e[0]) not in seen]


def build_bvh(tris, ids):
    """Median-split BVH over triangle ids (only used to trace the sun at generation time)."""
    pts = [p for i in ids for p in tris[i][:3]]
    lo, hi = [min(p[k] for p in pts) for k in range(3)], [max(p[k] for p in pts) for k in range(3)]
    if len(ids) <= 8:
        return (lo, hi, None, None, ids)
    ax = max(range(3), key=lambda k: hi[k] - lo[k])
    ids = sorted(ids, key=lambda i: tris[i][0][ax] + tris[i][1][ax] + tris[i][2][ax])
    h = len(ids) // 2
    return (lo, hi, build_bvh(tris, ids[:h]), build_bvh(tris, ids[h:]), None)


def slab(node, o, inv, t_max):
    """Entry distance of the ray into the node's box, or None if it misses before t_max."""
    t0, t1 = 0.0, t_max
    for k in range(3):
        ta, tb = (node[0][k] - o[k]) * inv[k], (node[1][k] - o[k]) * inv[k]
        if ta > tb:
            ta, tb = tb, ta
        if ta > t0:
            t0 = ta
        if tb < t1:
            t1 = tb
    return t0 if t0 <= t1 else None


def trace(bvh, tris, o, d, skip=()):
    """First hit (t, tri index) of ray o + t d, Moller-Trumbore, ignoring groups in skip."""
    inv = [1.0 / c if abs(c) > 1e-12 else 1e30 for c in d]
    best_t, best, stack = 1e30, None, [(0.0, bvh)]
    while stack:
        tn, (lo, hi, l, r, ids) = stack.pop()
        if tn > best_t:                     # box entered beyond the closest hit so far
            continue
        if ids is None:                     # push the farther child first: nearer one pops first
            kids = [(t, n) for n in (l, r) for t in [slab(n, o, inv, best_t)] if t is not None]
            stack += sorted(kids, key=lambda c: -c[0])
            continue
        for i in ids:
            p0, p1, p2, g = tris[i]
            if g in skip:
                continue
            e1, e2 = sub(p1, p0), sub(p2, p0)
            pv = cross(d, e2); det = dot(e1, pv)
            if abs(det) < 1e-18:
                continue
            tv = sub(o, p0); u = dot(tv, pv) / det
            if u < 0 or u > 1:
                continue
            qv = cross(tv, e1); v = dot(d, qv) / det
            if v < 0 or u + v > 1:
                continue
            t = dot(e2, qv) / det
            if 1e-9 < t < best_t:
                best_t, best = t, i
    return best_t, best


def accel(m):
    """(bvh, triangles) of the mesh for trace(): triangles as (p0, p1, p2, group index)."""
    tris = [(m.verts[a], m.verts[b], m.verts[c], g) for g, (_, _, ts) in enumerate(m.groups) for a, b, c, _ in ts]
    return build_bvh(tris, list(range(len(tris)))), tris


def sun_study(m, sun, skip=(), nx=20, nz=240):
    """Shoot a uniform grid of sun rays through the outer window opening (equal flux each) and
    tally what they hit first. Rays start outside, so a miss would be a light leak."""
    bvh, tris = accel(m)
    names = [g[0] for g in m.groups]
    skip = {names.index(s) for s in skip}
    hits, floor_pts = {}, []
    for i in range(nx):
        for k in range(nz):
            p = (WX0 + (i + 0.5) / nx * (WX1 - WX0), RY + WALL_T, WZ0 + (k + 0.5) / nz * (WZ1 - WZ0))
            o = (p[0] - 0.5 * sun[0], p[1] - 0.5 * sun[1], p[2] - 0.5 * sun[2])
            t, tri = trace(bvh, tris, o, sun, skip)
            need(tri is not None, "sun ray through the window escaped the room: leak")
            name = names[tris[tri][3]]
            hits[name] = hits.get(name, 0) + 1
            if name == "room_floor":
                floor_pts.append((o[0] + t * sun[0], o[1] + t * sun[1], 0.0))
    return {n: c / (nx * nz) for n, c in sorted(hits.items())}, floor_pts, (bvh, tris)


def parts(m):
    """Triangles (vertex indices) by part tag; every triangle must have an area."""
    by_part = {}
    for _, _, ts in m.groups:
        for a, b, c, part in ts:
            n = cross(sub(m.verts[b], m.verts[a]), sub(m.verts[c], m.verts[a]))
            need(dot(n, n) > 1e-20, "zero-area triangle in %s" % part)
            by_part.setdefault(part, []).append((a, b, c))
    return by_part


def check_solids(m, solids):
    """Each triangle list must be a closed, outward-facing solid."""
    for ts in solids:
        need(not open_edges(m, ts), "open solid")
        vol = sum(dot(m.verts[a], cross(m.verts[b], m.verts[c])) for a, b, c in ts) / 6
        need(vol > 0, "solid faces inward")


def check(m):
    total, counts = 0, []
    for name, _, ts in m.groups:
        counts.append((name, len(ts))); total += len(ts)
    for p in m.verts:
        need(all(math.isfinite(c) for c in p), "non-finite vertex")
    by_part = parts(m)
    # The room cavity (floor, ceiling, walls, window-wall room side, reveal) must be consistently
    # wound and closed except for exactly the window's outer rim: the only way in for light.
    cav = [t for p in ("floor", "ceiling", "walls", "inner", "reveal") for t in by_part[p]]
    rim = open_edges(m, cav)
    need(len(rim) == 4 and all(m.verts[v][1] == round(RY + WALL_T, 6) for e in rim for v in e),
         "room is open somewhere other than the window: %s" % rim)
    # The wall slab and every furniture/blind piece must be a closed, outward-facing solid.
    solids = [by_part["inner"] + by_part["reveal"] + by_part["slab"]]
    solids += [ts for p, ts in by_part.items() if p.startswith(("slat", "box"))]
    check_solids(m, solids)
    f = [m.verts[v] for v in m.groups[0][2][0][:3]]
    need(cross(sub(f[1], f[0]), sub(f[2], f[0]))[2] > 0, "floor must face up")
    # Camera strictly inside the room and outside all furniture boxes.
    e = CAM["eye"]
    need(0 < e[0] < RX and 0 < e[1] < RY and 0 < e[2] < RZ, "camera outside room")
    for lo, hi in m.boxes:
        need(not all(lo[k] <= e[k] <= hi[k] for k in range(3)), "camera inside furniture")
    # The whole window (hence all the blinds) and the table must be in frame.
    for p in [(x, RY, z) for x in (WX0, WX1) for z in (WZ0, WZ1)] + [(2.6, 2.0, 0.76)]:
        need(in_frame(p), "not in frame: %s" % (p,))
    return total, counts


def in_frame(p, cam=None):
    """Does world point p project inside the (square) image of cam (default: this scene's)?"""
    cam = cam or CAM
    eye, fwd = cam["eye"], norm(sub(cam["target"], cam["eye"]))
    right = norm(cross(fwd, cam["up"])); up = cross(right, fwd)
    q = sub(p, eye); z = dot(q, fwd); th = math.tan(math.radians(cam["fov_y"]) / 2)
    return z > 0 and abs(dot(q, right) / z) <= th and abs(dot(q, up) / z) <= th


def camera_sees(p, accel, cam=None, eps=1e-4):
    """Is world point p in frame and unoccluded from the eye of cam (default: this scene's)?"""
    cam = cam or CAM
    if not in_frame(p, cam):
        return False
    eye = cam["eye"]; q = sub(p, eye); dist = math.sqrt(dot(q, q))
    t, _ = trace(accel[0], accel[1], eye, norm(q))
    return t > dist - eps


# ---------------------------------------------------------------- output
def fmt(v): return "%.6f" % v


def write_obj(out, name, tool, m, total):
    """<out>/<name>.obj, using <name>.mtl: vertices, then each group's faces."""
    with open(os.path.join(out, name + ".obj"), "w", newline="\n") as f:
        f.write("# %s scene, generated by %s; do not edit by hand\n" % (name, tool))
        f.write("# %d vertices, %d triangles; +Z up, metres, CCW front faces\nmtllib %s.mtl\n" % (len(m.verts), total, name))
        f.writelines("v %s %s %s\n" % tuple(fmt(c) for c in p) for p in m.verts)
        for group, mtl, ts in m.groups:
            f.write("o %s\nusemtl %s\n" % (group, mtl))
            f.writelines("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c, _ in ts)


def write(out, m, sun, total, counts, study, bare, seen):
    os.makedirs(out, exist_ok=True)
    write_obj(out, "blinds", "tools/make_blinds.py", m, total)
    with open(os.path.join(out, "blinds.mtl"), "w", newline="\n") as f:
        f.write("# blinds scene materials (Lambertian; slats slightly glossy). No emitters.\n")
        for name, kd, extra in MATERIALS:
            f.write("\nnewmtl %s\nKd %s\n" % (name, " ".join("%.3f" % c for c in kd)))
            f.writelines(x + "\n" for x in extra)
    d = lambda o: json.dumps(o)
    with open(os.path.join(out, "blinds.json"), "w", newline="\n") as f:
        f.write('{\n  "camera": %s,\n  "meshes": [%s],\n  "lights": [\n    %s,\n    %s\n  ],\n'
                '  "portals": [%s],\n  "render": %s\n}\n' % (
            d(CAM), d({"obj": "blinds.obj"}),
            d({"type": "directional", "direction": sun, "irradiance": SUN_E}),
            d({"type": "environment", "radiance": SKY_L}),
            # The window's outer opening, counter-clockwise seen from the room: sun and sky
            # light paths start there, and the sky's direct light is VPLs across it.
            d({"corners": [[WX0, RY + WALL_T, WZ0], [WX1, RY + WALL_T, WZ0], [WX1, RY + WALL_T, WZ1],
                           [WX0, RY + WALL_T, WZ1]]}),
            # Progressive lightcuts by default (docs/results.md, "Equal time against the path
            # tracer"): the sun exactly and the sky through the portal sampled at each of 64
            # stratified camera samples per pixel, with the clamp's near field (b1 = 0.3: within
            # about 2 m) path-traced by compensation; one cut of at most 50 clusters over 20k
            # VPLs per pixel carries the far field. About 10 s per iteration at 512x512, 2 cores.
            d(RENDER)))
    fr, pts = study
    box = lambda ps: "x %.2f..%.2f m, y %.2f..%.2f m" % (min(p[0] for p in ps), max(p[0] for p in ps),
                                                         min(p[1] for p in ps), max(p[1] for p in ps))
    others = ", ".join("%s %.1f%%" % (n, 100 * v) for n, v in fr.items())
    rows = "\n".join("| %s | %d |" % c for c in counts)
    with open(os.path.join(out, "README.md"), "w", newline="\n") as f:
        f.write(README % dict(total=total, rows=rows, sun=sun, elev=SUN_ELEV, azim=SUN_AZIM,
                              frac=100 * fr.get("room_floor", 0), others=others, patch=box(pts),
                              cx=sum(p[0] for p in pts) / len(pts), cy=sum(p[1] for p in pts) / len(pts),
                              bare=box(bare), seen=100 * seen, render=json.dumps(RENDER), period=100 * SLAT_PITCH * abs(sun[1] / sun[2]), E=SUN_E, **CAM, L=SKY_L))


README = """# blinds: room lit through venetian blinds

Sun and sky reach a closed room only through one window with venetian blinds, so almost all
light inside is indirect and the slats are the detailed geometry; after the scene of Figure 1
of Progressive Lightcuts (Davidovic et al. 2012). Generated: do not edit the files by hand.

Regenerate (deterministic, same bytes every run): `python3 tools/make_blinds.py` (`--out DIR` to write elsewhere).

## Conventions
- Right-handed, +Z up, metres. Triangles only, flat shading (no `vn`, no `vt`, no textures).
- Front face = counter-clockwise winding, normal = normalize(cross(v1-v0, v2-v0)). Room floor,
  ceiling and walls face into the room; furniture, slats, cords, head rail and the window-wall
  slab are closed solids facing outwards.
- No `Ke` anywhere: light comes only from the directional sun (irradiance %(E)s) and the uniform
  sky (radiance %(L)s). The room is closed (checked at generation: its surfaces are
  consistently wound and share edges vertex-for-vertex), so light enters only through the window.

## Dimensions
- Room interior x 0..5, y 0..4, z 0..2.8. Window wall at y = 4 is a slab 0.2 m thick (outer face
  y = 4.2) with an opening x 1.3..3.7, z 0.8..2.4 (2.4 m x 1.6 m, sill 0.8 m) and a 4-face reveal.
- Blinds in the middle of the reveal (y = 4.1): 40 slats, 2.36 m wide, 25 mm deep, 2 mm thick,
  1.5 mm crown (8 arc segments), pitch 38 mm, tilted 35 deg with the room-side edge up;
  3 ladders (2 strings of 3 mm each) and a head rail.
- Furniture: table (x 2.0..3.2, y 1.6..2.4, top at 0.76 m), sofa on the right wall, two stacked
  boxes left of the window, a bookshelf right of the window. No ground outside (the sky is seen
  below the horizon too).
- Portal: the window's outer opening (y = 4.2, x 1.3..3.7, z 0.8..2.4, facing into the room).
  Light paths from sun and sky start on it, and the sky's direct light is sampled through it
  (or, with `--direct vpl`, VPLs across it), so every VPL lands inside; nothing stands outside
  in front of it, so this is exact (docs/scene-format.md).
- Render defaults (the `render` block, docs/results.md): %(render)s.
- Camera: eye %(eye)s, target %(target)s, up +z, fov_y %(fov_y).0f deg, %(width)dx%(height)d.

## Triangles: %(total)d
| group | triangles |
|---|---|
%(rows)s

## Sun patch
Sun direction (travel) %(sun)s: elevation %(elev).0f deg, azimuth %(azim).0f deg from -y.
Computed at generation time by tracing a 20 x 240 grid of sun rays (equal flux each) through the
outer window opening against the mesh (grid estimates, so a few per cent of aliasing):

- %(frac).1f%% of the sun flux entering the window reaches the floor directly, in stripes
  (one per slat gap, period %(period).1f cm along y) between the slat shadows, within
  %(patch)s (centroid x %(cx).2f, y %(cy).2f). The table top also gets stripes.
- First hits by group: %(others)s. No ray escapes (none hits nothing).
- Without the blinds the patch would be %(bare)s.
- %(seen).0f%% of the sunlit floor points are visible from the camera (the rest are hidden by
  the table or are outside the frame).
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--out", default=os.path.join(root, "scenes", "blinds"))
    args = ap.parse_args()
    el, az = math.radians(SUN_ELEV), math.radians(SUN_AZIM)
    sun = [round(c, 6) + 0.0 for c in (math.cos(el) * math.sin(az), -math.cos(el) * math.cos(az), -math.sin(el))]
    m = Mesh()
    build_room(m); build_blinds(m); build_furniture(m)
    total, counts = check(m)
    fr, pts, accel = sun_study(m, sun)
    bare = sun_study(m, sun, ("blind_slats", "blind_cords", "blind_headrail"))[1]
    need(fr.get("room_floor", 0) > 0.05 and pts, "sun does not reach the floor past the slats")
    seen = sum(camera_sees((p[0], p[1], 1e-3), accel) for p in pts[::7]) / len(pts[::7])
    write(args.out, m, sun, total, counts, (fr, pts), bare, seen)
    print("make_blinds: %d tris (%s); sun->floor %.1f%% of window flux; wrote %s" % (
        total, ", ".join("%s %d" % c for c in counts), 100 * fr["room_floor"], args.out))


if __name__ == "__main__":
    main()
