#!/usr/bin/env python3
"""Exports a plc scene (JSON with OBJ/MTL meshes of Lambertian MTL materials and Ke) to one
glTF 2.0 file with an embedded buffer, for the tests that load a scene both ways
(tests/stat/mitsuba_test.cpp) and as an example of what plc reads.

    python3 tools/export_gltf.py scenes/cornell-box/cornell-box.json scenes/cornell-box/gltf/cornell-box.gltf

Each material is a mesh of flat triangles: metallic 0 and KHR_materials_specular's
specularFactor 0 (a pure diffuse base, which plain glTF cannot say), its Kd the base colour;
Ke an emissive factor with KHR_materials_emissive_strength. The camera is a perspective
camera node (yfov, aspect ratio). Only what the bundled Cornell boxes use is handled.
"""
import base64
import json
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from export_mitsuba import parse_mtl, split_obj  # noqa: E402


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(a):
    l = math.sqrt(sum(x * x for x in a))
    return [x / l for x in a]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    scene = json.load(open(src))
    blob = bytearray()
    gl = {"asset": {"version": "2.0", "generator": "plc tools/export_gltf.py"}, "scene": 0, "scenes": [{"nodes": []}],
          "nodes": [], "meshes": [], "materials": [], "accessors": [], "bufferViews": [],
          "extensionsUsed": ["KHR_materials_specular", "KHR_materials_emissive_strength"]}

    def view(data, target):
        while len(blob) % 4:
            blob.append(0)
        gl["bufferViews"].append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob.extend(data)
        return len(gl["bufferViews"]) - 1

    for mesh in scene["meshes"]:
        v, vn, vt, faces, mtllib = split_obj(os.path.join(os.path.dirname(src), mesh["obj"]))
        mats = parse_mtl(mtllib) if mtllib else {}
        for name, fs in faces.items():
            m = mats.get(name, {"Kd": [0.5] * 3})
            if any(m.get("Ks", [0])):
                sys.exit("export_gltf: material %s has Ks (only Lambertian materials are exported)" % name)
            pos = []
            for f in fs:
                for c in f[:3]:
                    i = int(c.split("/")[0])
                    pos.append([float(x) for x in v[i - 1 if i > 0 else len(v) + i]])
            data = b"".join(struct.pack("<3f", *p) for p in pos)
            lo = [min(p[k] for p in pos) for k in range(3)]
            hi = [max(p[k] for p in pos) for k in range(3)]
            gl["accessors"].append({"bufferView": view(data, 34962), "componentType": 5126, "count": len(pos), "type": "VEC3",
                                    "min": lo, "max": hi})
            idx = struct.pack("<%dI" % len(pos), *range(len(pos)))
            gl["accessors"].append({"bufferView": view(idx, 34963), "componentType": 5125, "count": len(pos), "type": "SCALAR"})
            mat = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": m["Kd"] + [1.0], "metallicFactor": 0.0,
                                                           "roughnessFactor": 1.0},
                   "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}}}
            ke = m.get("Ke", [0, 0, 0])
            if any(ke):
                k = max(ke)
                mat["emissiveFactor"] = [x / k for x in ke]
                mat["extensions"]["KHR_materials_emissive_strength"] = {"emissiveStrength": k}
            gl["materials"].append(mat)
            gl["meshes"].append({"name": name, "primitives": [{"attributes": {"POSITION": len(gl["accessors"]) - 2},
                                                                "indices": len(gl["accessors"]) - 1,
                                                                "material": len(gl["materials"]) - 1}]})
            gl["nodes"].append({"name": name, "mesh": len(gl["meshes"]) - 1})
            gl["scenes"][0]["nodes"].append(len(gl["nodes"]) - 1)
    cam = scene["camera"]
    eye, target, up = cam["eye"], cam["target"], cam.get("up", [0, 0, 1])
    fwd = normalize(sub(target, eye))
    right = normalize(cross(fwd, up))
    upv = cross(right, fwd)
    back = [-x for x in fwd]
    # Column-major camera-to-world: +X right, +Y up, -Z forward.
    matrix = right + [0] + upv + [0] + back + [0] + eye + [1]
    gl["cameras"] = [{"type": "perspective", "perspective": {"yfov": math.radians(cam["fov_y"]),
                                                             "aspectRatio": cam["width"] / cam["height"], "znear": 0.01}}]
    gl["nodes"].append({"name": "camera", "camera": 0, "matrix": matrix})
    gl["scenes"][0]["nodes"].append(len(gl["nodes"]) - 1)
    if scene.get("lights"):
        sys.exit("export_gltf: the scene's lights are not exported")
    gl["buffers"] = [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}]
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w") as fh:
        json.dump(gl, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
