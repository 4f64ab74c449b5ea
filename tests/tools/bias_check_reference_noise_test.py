#!/usr/bin/python3
"""tools/bias_check.py --path on the furnace (closed Lambertian box, Le = 1, albedo 0.5:
radiance 2 everywhere), where the exact answer shows what the tool can only estimate. The
reference is a noisy path-traced image (2 samples a pixel), the --path image an independent
one (1 sample, another seed).
- The reference's relative block noise that the tool estimates from the two path-traced
  images matches its true value, from the exact answer.
- An unbiased (compensated) lightcuts render: without --path the reference's noise poses as
  bias; with it, the excess goes.
- A biased one (clamped at b = 1 with neither compensation nor relaxation, which loses about
  2% of the light): with --path the excess is its true bias, from the exact answer.
Usage: bias_check_reference_noise_test.py PLC SOURCE_DIR"""
import os
import re
import subprocess
import sys
import tempfile

plc, src = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(src, "tools"))
import bias_check  # noqa: E402

scene = os.path.join(src, "scenes/furnace/furnace.json")
size = ["--width", "64", "--height", "64"]


def render(out, *args):
    subprocess.run([plc, "render", scene] + size + list(args) + ["-q", "-o", out], check=True)


def check(tmp, final, early, with_path):
    cmd = ["python3", os.path.join(src, "tools/bias_check.py"), "--plc", plc]
    if with_path:
        cmd += ["--path", os.path.join(tmp, "path.exr"), "1", "2"]
    cmd += [final, "4", early, "2", os.path.join(tmp, "ref.exr")]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    print(out, end="")
    m = re.search(r"final \(4 iterations\): rms deviation ([0-9.]+), noise ([0-9.]+), "
                  r"(?:reference noise ([0-9.]+), )?excess ([0-9.]+)", out)
    assert m, "bias_check printed no verdict"
    dev, noise, ref, excess = (float(g) if g is not None else None for g in m.groups())
    assert (ref is not None) == with_path, "the reference's noise is printed with --path alone"
    return noise, ref, excess


def true_block_rms(tmp, image):
    """rms over 8x8 blocks of the relative deviation from the exact 2."""
    w, h, px = bias_check.load(plc, image, tmp)
    b = bias_check.blocks(w, h, px, 8)
    return (sum(((x - 2.0) / 2.0) ** 2 for x in b) / len(b)) ** 0.5


with tempfile.TemporaryDirectory() as tmp:
    p = lambda name: os.path.join(tmp, name)
    render(p("ref.exr"), "--integrator", "path", "--spp", "2", "--iterations", "1", "--seed", "1")
    render(p("path.exr"), "--integrator", "path", "--spp", "1", "--iterations", "1", "--seed", "2")
    lc = ["--integrator", "lightcuts", "--vpls", "2000", "--seed", "3"]
    for it in ("4", "2"):
        render(p(f"unbiased-{it}.exr"), *lc, "--compensate", "--iterations", it)
        render(p(f"clamped-{it}.exr"), *lc, "--no-compensate", "--clamp", "1", "--alpha", "0", "--iterations", it)
    truth = true_block_rms(tmp, p("ref.exr"))

    _, _, excessWithout = check(tmp, p("unbiased-4.exr"), p("unbiased-2.exr"), False)
    noise, est, excess = check(tmp, p("unbiased-4.exr"), p("unbiased-2.exr"), True)
    # 64 blocks: the estimate's own spread is about 1/sqrt(32) = 18%; these seeds give 1.14.
    # The reference's share of the deviation from the path image, 1 / (N/n + 1) = 1/3, matters:
    # without it the estimate is sqrt(3) times too large and fails this.
    assert 0.7 < est / truth < 1.4, f"reference noise estimated {est}, truly {truth}"
    assert truth > 3 * noise, "the test needs a reference far noisier than the render"
    assert excessWithout > 0.5 * truth, f"without --path the reference's noise ({truth}) shows as excess"
    assert excess < 0.5 * excessWithout, f"with --path the excess {excess} stays (without: {excessWithout})"

    noise, est, excess = check(tmp, p("clamped-4.exr"), p("clamped-2.exr"), True)
    bias = max(0.0, true_block_rms(tmp, p("clamped-4.exr")) ** 2 - noise ** 2) ** 0.5
    assert bias > 0.02, f"the clamped render must be biased (true block bias {bias})"
    assert 0.7 < excess / bias < 1.3, f"excess {excess} against the clamped render's true bias {bias}"
print("ok")
