#!/usr/bin/env python3
"""Per-pass variance times seconds per pass: a renderer's inverse efficiency, no reference needed.

Renders one pass (one iteration) of SCENE with K seeds, takes every pixel's sample variance
over the seeds (per channel), averages it over pixels and channels (the expected squared
error of one pass, as RMS counts it, less any bias) and multiplies it by the mean seconds a
pass took (the --stats line's render_seconds, or the wall time). Lower is better; for two
unbiased methods, RMS(a) / RMS(b) at equal time tends to sqrt(cost(a) / cost(b)).

With --second-pass, the pass measured is each seed's second (iteration 1: with adaptive camera
samples, the first that uses the counts the first one measured): its image is 2 a - b, a the
two-iteration render and b the one-iteration render of the same seed, and its seconds those the
two-iteration render's --log gives it. --pass N measures pass N so (N + 1) a - N b, a the render
of N + 1 iterations and b of N: --pass 2 is the first whose mean count lightcuts chose itself
where the scene and the command line give no --spp.

Usage: tools/seed_variance.py [--plc build/plc] [--seeds K] [--second-pass | --pass N] [--label NAME] SCENE -- PLC_RENDER_ARGS...
Prints one JSON line: label, args, variance, rel_variance (each pixel's variance over its
squared mean plus 0.01, as relMSE weighs errors), seconds, cost (= variance * seconds) and its
standard error over the pixels (a rough one: pixels are not independent).
"""
import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = (int(x) for x in f.readline().split())
        scale = float(f.readline())
        ch = 3 if kind == b"PF" else 1
        data = f.read()
    fmt = ("<" if scale < 0 else ">") + "%df" % (w * h * ch)
    return w, h, ch, struct.unpack(fmt, data)


def write_pfm(path, w, h, values):
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(struct.pack("<%df" % len(values), *values))


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser()
    ap.add_argument("scene")
    ap.add_argument("--plc", default="build/plc")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--first-seed", type=int, default=1000)
    ap.add_argument("--label", default="")
    ap.add_argument("--var-out", default="", help="also write the per-pixel variance (channel mean) as a PFM")
    ap.add_argument("--mean-out", default="", help="also write the mean of the seeds' images as a PFM")
    ap.add_argument("--second-pass", action="store_true", help="measure each seed's second pass (see above)")
    ap.add_argument("--pass", dest="pass_index", type=int, default=0, help="measure each seed's pass N (0-based; see above)")
    a = ap.parse_args(argv)
    if a.second_pass:
        a.pass_index = max(a.pass_index, 1)
    if a.pass_index < 0:
        sys.exit("seed_variance: --pass must be 0 or more")
    images, secs = [], []
    read_pfm_size = (0, 0)
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(a.seeds):
            out = os.path.join(tmp, "s%d.pfm" % k)
            cmd = [a.plc, "render", a.scene, "--iterations", str(max(1, a.pass_index)), "--seed", str(a.first_seed + k), "-q",
                   "--stats", "-o", out] + extra
            t0 = time.time()
            r = subprocess.run(cmd, capture_output=True, text=True)
            wall = time.time() - t0
            if r.returncode != 0:
                sys.exit("seed_variance: %s failed: %s" % (" ".join(cmd), r.stderr.strip()))
            sec = wall
            for line in r.stdout.splitlines():
                try:
                    st = json.loads(line)
                except ValueError:
                    continue
                for key in ("total_seconds", "render_seconds"):
                    if key in st:
                        sec = float(st[key])
                        break
            pw, ph, _, data = read_pfm(out)
            if a.pass_index > 0:
                nxt = a.pass_index + 1
                two = os.path.join(tmp, "t%d.pfm" % k)
                log = os.path.join(tmp, "t%d.csv" % k)
                cmd2 = [a.plc, "render", a.scene, "--iterations", str(nxt), "--seed", str(a.first_seed + k), "-q",
                        "--log", log, "-o", two] + extra
                r = subprocess.run(cmd2, capture_output=True, text=True)
                if r.returncode != 0:
                    sys.exit("seed_variance: %s failed: %s" % (" ".join(cmd2), r.stderr.strip()))
                _, _, _, both = read_pfm(two)
                data = [float(nxt) * x - float(nxt - 1) * y for x, y in zip(both, data)]
                with open(log) as f:
                    rows = [line.split(",") for line in f.read().splitlines()[1:]]
                sec = float(rows[nxt - 1][1]) - float(rows[nxt - 2][1])
            secs.append(sec)
            read_pfm_size = (pw, ph)
            images.append(data)
    n = len(images)
    npx = len(images[0])
    w, h = read_pfm_size
    pixvar = [0.0] * (npx // 3)
    total = 0.0
    total2 = 0.0
    rel = 0.0  # as relMSE weighs it (plc compare): variance / (mean^2 + 0.01), the seeds' mean for the reference
    for i in range(npx):
        s = 0.0
        s2 = 0.0
        for img in images:
            v = img[i]
            s += v
            s2 += v * v
        var = (s2 - s * s / n) / (n - 1)
        rel += var / ((s / n) ** 2 + 0.01)
        total += var
        total2 += var * var
        pixvar[i // 3] += var / 3
    if a.var_out:
        write_pfm(a.var_out, w, h, [v for v in pixvar for _ in range(3)])
    if a.mean_out:
        write_pfm(a.mean_out, w, h, [sum(img[i] for img in images) / n for i in range(npx)])
    order = sorted(pixvar, reverse=True)
    tot = sum(order) or 1.0
    share = {str(f): sum(order[:max(1, int(len(order) * f))]) / tot for f in (0.01, 0.1)}
    mean = total / npx
    sd = math.sqrt(max(0.0, total2 / npx - mean * mean) / npx)
    sec = sum(secs) / n
    print(json.dumps({"label": a.label, "args": " ".join(extra), "variance": mean, "rel_variance": rel / npx, "seconds": round(sec, 3), "seconds_each": [round(x, 3) for x in secs],
                      "cost": mean * sec, "cost_se": sd * sec,
                      "variance_share_of_top_pixels": share}))


if __name__ == "__main__":
    main()
