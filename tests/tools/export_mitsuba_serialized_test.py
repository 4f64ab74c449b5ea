#!/usr/bin/python3
"""tools/export_mitsuba.py with and without --serialized: the two Mitsuba exports of a bundled
scene (OBJ files, or one serialized file of a mesh per material) load as the same scene
(`plc info`) and render alike: with the same seed their difference is far below what another
seed changes. Usage: export_mitsuba_serialized_test.py PLC SOURCE_DIR"""
import os
import re
import subprocess
import sys
import tempfile

plc, src = sys.argv[1], sys.argv[2]


def run(*args):
    return subprocess.run([plc] + list(args), capture_output=True, text=True, check=True).stdout


def rms(a, b):
    m = re.search(r"rms=(\S+)", run("compare", a, b))
    assert m, "plc compare printed no rms"
    return float(m.group(1))


with tempfile.TemporaryDirectory() as tmp:
    for name in ("cornell-box", "cornell-glossy"):
        scene = os.path.join(src, "scenes", name, name + ".json")
        xml = {}
        for kind in ("obj", "serialized"):
            out = os.path.join(tmp, name + "-" + kind)
            subprocess.run(["python3", os.path.join(src, "tools/export_mitsuba.py")] + (["--serialized"] if kind == "serialized" else [])
                           + [scene, out], check=True)
            xml[kind] = os.path.join(out, name + ".xml")
        assert os.path.exists(os.path.join(tmp, name + "-serialized", "meshes.serialized"))
        assert not any(f.endswith(".obj") for f in os.listdir(os.path.join(tmp, name + "-serialized")))
        # The same scene, line for line, but its file name.
        info = {k: run("info", v).splitlines()[1:] for k, v in xml.items()}
        assert info["obj"] == info["serialized"], (info["obj"], info["serialized"])
        images = {}
        for kind, seed in (("obj", 1), ("serialized", 1), ("obj", 2)):
            images[(kind, seed)] = os.path.join(tmp, "%s-%s-%d.pfm" % (name, kind, seed))
            run("render", xml[kind], "--integrator", "path", "--width", "24", "--height", "24", "--spp", "16", "--seed",
                str(seed), "-q", "-o", images[(kind, seed)])
        same = rms(images[("serialized", 1)], images[("obj", 1)])
        noise = rms(images[("obj", 2)], images[("obj", 1)])
        print("%s: serialized against obj %.3g, another seed %.3g" % (name, same, noise))
        assert noise > 0
        assert same <= 0.01 * noise, "the serialized export renders differently"
print("ok")
