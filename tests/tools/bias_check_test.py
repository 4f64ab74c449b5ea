#!/usr/bin/python3
"""tools/bias_check.py --seeds on the furnace (closed Lambertian box, Le = 1, albedo 0.5:
radiance 2 everywhere), against that exact answer as a constant reference image: the tool's
prediction is one render's noise over sqrt(renders), and the lightcuts renders' average
matches the answer within a few times it. Usage: bias_check_test.py PLC SOURCE_DIR"""
import os
import re
import subprocess
import sys
import tempfile

plc, src = sys.argv[1], sys.argv[2]
w = h = 16
with tempfile.TemporaryDirectory() as tmp:
    ref = os.path.join(tmp, "two.pfm")
    with open(ref, "wb") as f:  # little-endian RGB floats, all 2
        f.write(b"PF\n%d %d\n-1\n" % (w, h))
        f.write(b"\x00\x00\x00\x40" * (w * h * 3))
    seeds = ",".join(str(k) for k in range(1, 13))
    out = subprocess.run(["python3", os.path.join(src, "tools/bias_check.py"), "--plc", plc, "--seeds", seeds, ref, "--",
                          os.path.join(src, "scenes/furnace/furnace.json"), "--integrator", "lightcuts",
                          "--compensate", "--vpls", "2000", "--width", str(w), "--height", str(h), "--iterations", "2"],
                         capture_output=True, text=True, check=True).stdout
print(out)
m = re.search(r"12 renders: noise of one ([0-9.]+); their average: rms deviation ([0-9.]+), predicted ([0-9.]+), "
              r"excess ([0-9.]+)", out)
assert m, "bias_check printed no verdict"
noise, dev, predicted, excess = map(float, m.groups())
assert noise > 0, "renders of other seeds must differ"
assert abs(predicted - noise / 12 ** 0.5) < 1e-4, "predicted: one render's noise over sqrt(12), no reference noise"
# Unbiased: the average deviates by about its noise. Loose bounds, for a check of few blocks
# (4) and renders (12): the seeds fix the images, so the test is deterministic; these seeds
# give 1.7 and 2.1 times the prediction. Compensated, so that every iteration is unbiased.
assert dev < 3 * predicted, f"deviation {dev} against a predicted {predicted}: lightcuts is biased in the furnace"
means = re.search(r"their mean ([-+0-9.]+) \(noise about ([0-9.]+)\)", out)
assert means and abs(float(means.group(1))) < 4 * float(means.group(2)), "image mean off the furnace's 2"
print("ok")
