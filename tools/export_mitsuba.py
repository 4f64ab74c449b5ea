#!/usr/bin/env python3
"""Exports a plc scene (JSON with OBJ/MTL meshes of MTL materials: Kd, Ks/Ns, Ke) to a
Mitsuba 0.6 XML scene beside one OBJ per material, for the tests that load a scene both ways
(tests/stat/mitsuba_test.cpp) and for users who want to check plc against Mitsuba.

    python3 tools/export_mitsuba.py [--serialized] scenes/cornell-box/cornell-box.json scenes/cornell-box/mitsuba

--serialized writes the meshes into one Mitsuba serialized file (meshes.serialized, version
4, one mesh per material, chosen by shapeIndex) instead of OBJ files.
The camera becomes a perspective sensor (lookat, fov along y); each MTL material a
twosided diffuse, or phong when it has Ks (plc's modified Phong is Mitsuba's phong); Ke an
area emitter on that material's shape; point, directional and uniform environment lights
their Mitsuba emitters. Only what the bundled scenes use is handled: anything else stops the
export with a message.
"""
import json
import os
import struct
import sys
import zlib


def parse_mtl(path):
    mats, cur = {}, None
    for line in open(path):
        t = line.split()
        if not t or t[0].startswith("#"):
            continue
        if t[0] == "newmtl":
            cur = mats.setdefault(t[1], {"Kd": [0.5] * 3})
        elif t[0] in ("Kd", "Ks", "Ke"):
            v = [float(x) for x in t[1:]]
            cur[t[0]] = v * 3 if len(v) == 1 else v
        elif t[0] == "Ns":
            cur["Ns"] = float(t[1])
        elif t[0] in ("Ka", "Ni", "illum", "d", "Tr"):
            pass
        else:
            sys.exit("export_mitsuba: %s: unsupported MTL key %s" % (path, t[0]))
    return mats


def split_obj(path):
    """Faces per material, with positions (and normals, texture coordinates) re-indexed."""
    v, vn, vt, faces, mtllib, mat = [], [], [], {}, None, None
    for line in open(path):
        t = line.split()
        if not t or t[0].startswith("#"):
            continue
        if t[0] == "v":
            v.append(t[1:4])
        elif t[0] == "vn":
            vn.append(t[1:4])
        elif t[0] == "vt":
            vt.append(t[1:3])
        elif t[0] == "f":
            faces.setdefault(mat, []).append(t[1:])
        elif t[0] == "usemtl":
            mat = t[1]
        elif t[0] == "mtllib":
            mtllib = os.path.join(os.path.dirname(path), " ".join(t[1:]))
    return v, vn, vt, faces, mtllib


def obj_index(text, src):
    """An OBJ index (1-based, or negative from the end of src) as a 0-based one."""
    i = int(text)
    return i - 1 if i > 0 else len(src) + i


def write_obj(path, v, vn, vt, faces):
    maps = [{}, {}, {}]
    out_v, out_vt, out_vn, out_f = [], [], [], []
    for f in faces:
        corners = []
        for c in f:
            parts = (c.split("/") + ["", ""])[:3]
            idx = []
            for k, (src, dst) in enumerate(((v, out_v), (vt, out_vt), (vn, out_vn))):
                if parts[k] == "":
                    idx.append("")
                    continue
                i = obj_index(parts[k], src)
                if i not in maps[k]:
                    maps[k][i] = len(dst) + 1
                    dst.append(src[i])
                idx.append(str(maps[k][i]))
            while idx and idx[-1] == "":
                idx.pop()
            corners.append("/".join(idx))
        out_f.append("f " + " ".join(corners))
    with open(path, "w") as fh:
        fh.write("# exported by tools/export_mitsuba.py\n")
        fh.writelines("v %s\n" % " ".join(p) for p in out_v)
        fh.writelines("vt %s\n" % " ".join(p) for p in out_vt)
        fh.writelines("vn %s\n" % " ".join(p) for p in out_vn)
        fh.write("\n".join(out_f) + "\n")


def serialized_mesh(v, vn, vt, faces):
    """One mesh of a serialized file (header and zlib stream): a vertex per distinct corner
    (position, texture coordinate and normal indices), triangles fanned from each face."""
    key_of, verts, tris = {}, [], []
    for f in faces:
        corner = []
        for c in f:
            parts = [obj_index(x, src) if x else None for x, src in zip((c.split("/") + ["", ""])[:3], (v, vt, vn))]
            key = tuple(parts)
            if key not in key_of:
                key_of[key] = len(verts)
                verts.append(key)
            corner.append(key_of[key])
        for k in range(1, len(corner) - 1):
            tris += [corner[0], corner[k], corner[k + 1]]
    has_uv, has_n = all(k[1] is not None for k in verts), all(k[2] is not None for k in verts)
    raw = struct.pack("<I", 0x1000 | (1 if has_n else 0) | (2 if has_uv else 0)) + b"plc\0"
    raw += struct.pack("<QQ", len(verts), len(tris) // 3)
    raw += b"".join(struct.pack("<3f", *map(float, v[k[0]][:3])) for k in verts)
    if has_n:
        raw += b"".join(struct.pack("<3f", *map(float, vn[k[2]][:3])) for k in verts)
    if has_uv:  # Mitsuba's v runs down, OBJ's up
        raw += b"".join(struct.pack("<2f", float(vt[k[1]][0]), 1.0 - float(vt[k[1]][1])) for k in verts)
    raw += struct.pack("<%dI" % len(tris), *tris)
    return struct.pack("<HH", 0x041C, 4) + zlib.compress(raw, 9)


def rgb(name, c):
    return '<rgb name="%s" value="%g, %g, %g"/>' % (name, c[0], c[1], c[2])


def main():
    args = sys.argv[1:]
    as_serialized = args[:1] == ["--serialized"]
    if as_serialized:
        args = args[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    src, out = args
    blobs = []  # the serialized meshes, in shapeIndex order
    scene = json.load(open(src))
    os.makedirs(out, exist_ok=True)
    cam = scene["camera"]
    x = ['<?xml version="1.0" encoding="utf-8"?>', "<!-- exported from %s by tools/export_mitsuba.py -->" % os.path.basename(src),
         '<scene version="0.6.0">', '  <sensor type="perspective">', '    <string name="fovAxis" value="y"/>',
         '    <float name="fov" value="%g"/>' % cam["fov_y"], '    <transform name="toWorld">',
         '      <lookat origin="%g, %g, %g" target="%g, %g, %g" up="%g, %g, %g"/>'
         % tuple(cam["eye"] + cam["target"] + cam.get("up", [0, 0, 1])), "    </transform>",
         '    <film type="hdrfilm">', '      <integer name="width" value="%d"/>' % cam["width"],
         '      <integer name="height" value="%d"/>' % cam["height"], '      <rfilter type="box"/>', "    </film>", "  </sensor>"]
    for k in scene.get("materials", {}):
        sys.exit("export_mitsuba: JSON materials are not exported (%s)" % k)
    for i, mesh in enumerate(scene["meshes"]):
        obj = os.path.join(os.path.dirname(src), mesh["obj"])
        v, vn, vt, faces, mtllib = split_obj(obj)
        mats = parse_mtl(mtllib) if mtllib else {}
        for name, fs in faces.items():
            m = mats.get(name, {"Kd": [0.5] * 3})
            if as_serialized:
                x.append('  <shape type="serialized">')
                x.append('    <string name="filename" value="meshes.serialized"/>')
                x.append('    <integer name="shapeIndex" value="%d"/>' % len(blobs))
                blobs.append(serialized_mesh(v, vn, vt, fs))
            else:
                file = "mesh%d_%s.obj" % (i, name or "default")
                write_obj(os.path.join(out, file), v, vn, vt, fs)
                x.append('  <shape type="obj">')
                x.append('    <string name="filename" value="%s"/>' % file)
            if not vn:  # Mitsuba would smooth a mesh without normals
                x.append('    <boolean name="faceNormals" value="true"/>')
            if any(m.get("Ks", [0])):
                x.append('    <bsdf type="twosided"><bsdf type="phong">%s%s<float name="exponent" value="%g"/></bsdf></bsdf>'
                         % (rgb("diffuseReflectance", m["Kd"]), rgb("specularReflectance", m["Ks"]), m.get("Ns", 1)))
            else:
                x.append('    <bsdf type="twosided"><bsdf type="diffuse">%s</bsdf></bsdf>' % rgb("reflectance", m["Kd"]))
            if any(m.get("Ke", [0])):
                x.append('    <emitter type="area">%s</emitter>' % rgb("radiance", m["Ke"]))
            x.append("  </shape>")
    for l in scene.get("lights", []):
        if l["type"] == "point":
            x.append('  <emitter type="point"><point name="position" x="%g" y="%g" z="%g"/>%s</emitter>'
                     % tuple(l["position"] + [rgb("intensity", l["intensity"])]))
        elif l["type"] == "directional" and "angular_radius" not in l:
            x.append('  <emitter type="directional"><vector name="direction" x="%g" y="%g" z="%g"/>%s</emitter>'
                     % tuple(l["direction"] + [rgb("irradiance", l["irradiance"])]))
        elif l["type"] == "environment" and "radiance" in l:
            x.append('  <emitter type="constant">%s</emitter>' % rgb("radiance", l["radiance"]))
        else:
            sys.exit("export_mitsuba: light %s is not exported" % json.dumps(l))
    x.append("</scene>")
    if blobs:  # the meshes one after another, then where each starts and how many
        starts = [sum(len(b) for b in blobs[:k]) for k in range(len(blobs))]
        with open(os.path.join(out, "meshes.serialized"), "wb") as fh:
            fh.write(b"".join(blobs) + struct.pack("<%dQI" % len(blobs), *(starts + [len(blobs)])))
    name = os.path.splitext(os.path.basename(src))[0]
    with open(os.path.join(out, name + ".xml"), "w") as fh:
        fh.write("\n".join(x) + "\n")


if __name__ == "__main__":
    main()
