#!/usr/bin/python3
"""Bias against noise of a progressive render, from `plc converge --images` output.

Usage: bias_check.py [--plc PATH] [--block N] [--path PATH.exr n N] FINAL.exr N EARLY.exr M REFERENCE.exr
FINAL is the average of N iterations, EARLY that of its first M (the `-early-M.exr` image
converge writes beside it). The iterations are independent, so FINAL - EARLY measures FINAL's
own noise: var(FINAL) = var(FINAL - EARLY) * M / (N - M). Over the N x N pixel blocks
(default 8), with relative block deviations d_b = (FINAL_b - REF_b) / REF_b:
  mean d_b^2 = bias^2 + noise^2 + (reference noise)^2,
so bias^2 + (reference noise)^2 = mean d_b^2 - noise^2, printed as `excess`: at or below
noise^2 the bias is below the render's noise. The same for the image mean, and for EARLY
(whose noise is FINAL's times sqrt(N/M)), so that the trend with iterations shows.
Images are read through `plc compare` (|X - 0| written as PFM), so only plc is needed.

The reference's own noise: with --path PATH.exr n N, PATH is a path-traced image of n samples
per pixel, independent of the reference (another seed) of N samples by the same path tracer.
Both being unbiased, mean over blocks of ((PATH_b - REF_b) / REF_b)^2 = s^2/n + s^2/N, so the
reference's relative block noise is s^2/N = that mean / (N/n + 1), and it is taken out of the
excess too: excess^2 = mean d_b^2 - noise^2 - (reference noise)^2, the bias alone. For the
image mean it prints only a rough scale of the reference's noise (from one draw).

Independent renders: bias_check.py [--plc PATH] [--block N] [--reference-noise X]
                                   --seeds S1,S2[,...] REFERENCE.exr -- SCENE [plc render options]
renders SCENE once per seed (`plc render SCENE OPTIONS --seed S`), then over the blocks: each
render's own noise from the renders' spread about their average, the average's rms deviation
from REFERENCE, and what the noise alone predicts for it (noise^2 / K, plus X^2: the
reference's own relative block noise, if known). What the renders share beyond that is the
bias (with the reference's noise, where X is not given): printed as `excess`. Unlike the
early image of one render, K renders catch heavy-tailed noise (fireflies of single
iterations) in their spread.
"""
import os
import struct
import subprocess
import sys
import tempfile


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = f.read()
    c = 3 if kind == b"PF" else 1
    vals = struct.unpack(("<" if scale < 0 else ">") + "f" * (w * h * c), data)
    # rows bottom to top in PFM; the block statistics do not care about the order
    return w, h, [sum(vals[i * c:(i + 1) * c]) / c for i in range(w * h)]


def load(plc, path, tmp):
    zero = os.path.join(tmp, "zero.pfm")
    out = os.path.join(tmp, os.path.basename(path) + ".pfm")
    # First |X - X| (all zero), for the size; then |X - 0| = X, radiance being nonnegative.
    r = subprocess.run([plc, "compare", path, path, "--diff", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("bias_check: " + r.stderr.strip())
    w, h, _ = read_pfm(out)
    with open(zero, "wb") as f:
        f.write(b"PF\n%d %d\n-1\n" % (w, h))
        f.write(b"\0" * (w * h * 12))
    r = subprocess.run([plc, "compare", path, zero, "--diff", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("bias_check: " + r.stderr.strip())
    return read_pfm(out)


def blocks(w, h, px, n):
    out = []
    for by in range(h // n):
        for bx in range(w // n):
            s = 0.0
            for y in range(by * n, by * n + n):
                row = y * w
                s += sum(px[row + bx * n:row + bx * n + n])
            out.append(s / (n * n))
    return out


def lit_blocks(rb):
    """The blocks the reference lights (relative deviations are meaningless where it is black)."""
    return [i for i in range(len(rb)) if rb[i] > 1e-4 * max(rb)]


def independent(plc, n, seeds, ref, refNoise, renderArgs):
    if len(seeds) < 2:
        sys.exit("bias_check: --seeds needs two or more seeds")
    with tempfile.TemporaryDirectory() as tmp:
        images = []
        for seed in seeds:
            out = os.path.join(tmp, f"render-{seed}.exr")
            r = subprocess.run([plc, "render"] + renderArgs + ["--seed", str(seed), "-q", "-o", out],
                               capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit("bias_check: " + r.stderr.strip())
            images.append(load(plc, out, tmp))
        w, h, R = load(plc, ref, tmp)
    if any((iw, ih) != (w, h) for iw, ih, _ in images):
        sys.exit(f"bias_check: the renders and {ref} differ in size")
    k = len(images)
    bs = [blocks(w, h, px, n) for _, _, px in images]
    rb = blocks(w, h, R, n)
    keep = lit_blocks(rb)
    avg = {i: sum(b[i] for b in bs) / k for i in keep}
    noise2 = sum(sum(((b[i] - avg[i]) / rb[i]) ** 2 for b in bs) / (k - 1) for i in keep) / len(keep)
    dev2 = sum(((avg[i] - rb[i]) / rb[i]) ** 2 for i in keep) / len(keep)
    predicted2 = noise2 / k + refNoise ** 2
    mr = sum(R) / len(R)
    means = [sum(px) / len(px) / mr - 1 for _, _, px in images]
    mavg = sum(means) / k
    msd = (sum((m - mavg) ** 2 for m in means) / (k - 1)) ** 0.5
    print(f"blocks {n}x{n}: {len(keep)}; {k} renders: noise of one {noise2 ** 0.5:.4f}; their average: rms deviation "
          f"{dev2 ** 0.5:.4f}, predicted {predicted2 ** 0.5:.4f}, excess {max(0.0, dev2 - predicted2) ** 0.5:.4f}")
    print("image means: " + " ".join(f"{m:+.5f}" for m in means) +
          f"; their mean {mavg:+.5f} (noise about {msd / k ** 0.5:.5f})")


def main():
    args = sys.argv[1:]
    plc, n, seeds, refNoise, path = "build/plc", 8, None, 0.0, None
    while args and args[0].startswith("--") and args[0] != "--":
        if args[0] == "--plc":
            plc, args = args[1], args[2:]
        elif args[0] == "--block":
            n, args = int(args[1]), args[2:]
        elif args[0] == "--seeds":
            seeds, args = [int(x) for x in args[1].split(",")], args[2:]
        elif args[0] == "--reference-noise":
            refNoise, args = float(args[1]), args[2:]
        elif args[0] == "--path":
            path, args = (args[1], float(args[2]), float(args[3])), args[4:]
        else:
            sys.exit(__doc__)
    if seeds is not None:
        if len(args) < 3 or args[1] != "--":
            sys.exit(__doc__)
        independent(plc, n, seeds, args[0], refNoise, args[2:])
        return
    if len(args) != 5:
        sys.exit(__doc__)
    final, N, early, M, ref = args[0], int(args[1]), args[2], int(args[3]), args[4]
    if not 0 < M < N:
        sys.exit("bias_check: need 0 < M < N")
    if path is not None and not (path[1] > 0 and path[2] > 0):
        sys.exit("bias_check: --path needs positive sample counts")
    with tempfile.TemporaryDirectory() as tmp:
        w, h, F = load(plc, final, tmp)
        _, _, A = load(plc, early, tmp)
        _, _, R = load(plc, ref, tmp)
        P = None
        if path is not None:
            pw, ph, P = load(plc, path[0], tmp)
            if (pw, ph) != (w, h):
                sys.exit(f"bias_check: {path[0]} and {ref} differ in size")
    fb, ab, rb = blocks(w, h, F, n), blocks(w, h, A, n), blocks(w, h, R, n)
    keep = lit_blocks(rb)
    k = M / (N - M)
    noise2 = sum(((fb[i] - ab[i]) / rb[i]) ** 2 for i in keep) / len(keep) * k
    dev2 = sum(((fb[i] - rb[i]) / rb[i]) ** 2 for i in keep) / len(keep)
    edev2 = sum(((ab[i] - rb[i]) / rb[i]) ** 2 for i in keep) / len(keep)
    enoise2 = noise2 * N / M
    mf, ma, mr = sum(F) / len(F), sum(A) / len(A), sum(R) / len(R)
    mnoise = abs(mf - ma) / mr * k ** 0.5
    ref2, mref = 0.0, 0.0  # the reference's relative block noise squared, its image mean's noise
    if P is not None:
        pb = blocks(w, h, P, n)
        share = 1.0 / (path[2] / path[1] + 1.0)  # (s^2/N) / (s^2/n + s^2/N)
        ref2 = sum(((pb[i] - rb[i]) / rb[i]) ** 2 for i in keep) / len(keep) * share
        mref = abs(sum(P) / len(P) - mr) / mr * share ** 0.5  # one draw: a rough scale
    print(f"blocks {n}x{n}: {len(keep)}; final ({N} iterations): rms deviation {dev2 ** 0.5:.4f}, noise {noise2 ** 0.5:.4f}, "
          + (f"reference noise {ref2 ** 0.5:.4f}, " if P is not None else "")
          + f"excess {max(0.0, dev2 - noise2 - ref2) ** 0.5:.4f}; early ({M}): rms deviation {edev2 ** 0.5:.4f}, noise "
          f"{enoise2 ** 0.5:.4f}, excess {max(0.0, edev2 - enoise2 - ref2) ** 0.5:.4f}")
    # One difference FINAL - EARLY gives the image mean's noise: one draw of it, which can be
    # far below or above it (independent renders, --seeds, measure it properly).
    print(f"image mean: final {(mf - mr) / mr:+.5f} (noise about {mnoise:.5f} from one draw"
          + (f", the reference's about {mref:.5f}" if P is not None else "")
          + f"), early {(ma - mr) / mr:+.5f}")


if __name__ == "__main__":
    main()
