#!/usr/bin/python3
"""Where a lightcuts iteration's time goes: perf samples (self time) grouped by stage.

Usage: profile_iteration.py [--plc PATH] -- SCENE [plc render options ...]
Runs `perf record` on `plc render SCENE ... -q -o /tmp/...exr` and prints a markdown table of
the share of samples per stage. Needs Debian's linux-perf (`perf`). Stages, by symbol:
rays (Embree and the tracer calls), VPL generation, light-tree build, cut selection (bounds
and heap), VPL shading (the cluster representatives' contributions), sampled direct light,
compensation and its paths, camera and film (the pixel loop, surface points), math library,
other.
"""
import os
import re
import subprocess
import sys
import tempfile

STAGES = [  # (stage, pattern on "dso symbol"), first match wins
    ("rays (Embree, tracer)", r"libembree|Tracer::|rtc"),
    ("VPL generation (light paths)", r"traceLightPath|generateVpls"),
    ("light-tree build", r"Builder|buildLightTrees|LightTree::build|light_tree_build|parallel_sort|sort"),
    # The cut's loop first: its symbol, plc::lightcut<...cutRadiance...>, names the caller too.
    # shadePoint: where the lightcut loop is inlined in builds before sampled direct light.
    ("cut selection (bounds, heap)",
     r"clusterErrorBound|boxCosineBound|lightcut<|Bound|heap|CutEntry|shadePoint|PackedCone|cutFits"),
    # shadeCut: a shared cut shaded (cut sharing, fifth session).
    ("VPL shading (representatives)", r"perIntensity|ShadowBatch|vplContribution|bruteForceVpls|cutRadiance|shadeCut|resolvePending"),
    ("sampled direct light", r"DirectLighting|viewPortal|SphericalRect|PortalViews"),
    ("compensation and its paths", r"compensation|reflectedByPath|pathRadiance"),
    ("camera, surfaces, film", r"renderPass|surfacePoint|shadingPoint|Camera::|shadeSample|Bsdf::|spawn|Film|Image"),
    ("math library (libm)", r"libm\."),
]


def main():
    args = sys.argv[1:]
    plc = "build/plc"
    if args[:1] == ["--plc"]:
        plc, args = args[1], args[2:]
    if args[:1] == ["--"]:
        args = args[1:]
    if not args:
        sys.exit(__doc__)
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "perf.data")
        cmd = ["perf", "record", "-q", "-o", data, "--", plc, "render"] + args + ["-q", "-o", os.path.join(tmp, "x.exr")]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        rep = subprocess.run(["perf", "report", "-i", data, "--no-children", "--sort", "dso,symbol", "-g", "none",
                              "--percent-limit", "0"], capture_output=True, text=True, check=True).stdout
    shares = {name: 0.0 for name, _ in STAGES}
    shares["other"] = 0.0
    others = []
    for line in rep.splitlines():
        m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+\[.\]\s+(.*)", line)
        if not m:
            m = re.match(r"\s*([0-9.]+)%\s+(\S+)\s+\[k\]\s+(.*)", line)
            if not m:
                continue
        pct, key = float(m.group(1)), m.group(2) + " " + m.group(3)
        for name, pat in STAGES:
            if re.search(pat, key):
                shares[name] += pct
                break
        else:
            shares["other"] += pct
            if pct >= 0.5:
                name = re.sub(r"(\s+-)+\s*$", "", key)[:70]
                others.append(f"{name} {pct:.1f}%")
    print("| stage | share of samples |")
    print("| --- | --- |")
    for name, v in shares.items():
        print(f"| {name} | {v:.1f}% |")
    if others:
        print("\nother, 0.5% or more: " + ", ".join(others))


if __name__ == "__main__":
    main()
