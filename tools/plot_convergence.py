#!/usr/bin/python3
"""Log-log plot of RMS error against render time, one curve per configuration.

Usage: plot_convergence.py CONVERGE.csv OUT.png
The CSV is what `plc converge` writes (config,alpha,compensate,iteration,seconds,clamp,vpls,mean_cut,
compensation_hits,rms,relmse).
Needs Debian's python3-matplotlib (`make plot-deps`).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    series = {}
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            t, rms = float(row["seconds"]), float(row["rms"])
            if t > 0 and rms > 0:
                series.setdefault(row["config"], []).append((t, rms))
    if not series:
        sys.exit("plot_convergence: no data in " + sys.argv[1])
    fig, ax = plt.subplots(figsize=(6.4, 4.8), dpi=120)
    for name, pts in series.items():
        style = dict(color="black", linestyle="--") if name == "path" else {}
        if name.endswith("compensated"):
            style = dict(linestyle=":")
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], label=name, linewidth=1.6, **style)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("RMS error against the reference")
    title = sys.argv[1].rsplit("/", 1)[-1].removesuffix(".csv")
    ax.set_title("Progressive lightcuts: RMS over time (" + title + ")")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(sys.argv[2])


if __name__ == "__main__":
    main()
