#!/usr/bin/python3
"""Markdown table of RMS and relMSE at given times, one row per configuration.

Usage: converge_table.py CONVERGE.csv [SECONDS ...]   (default: 30 120 600)
The CSV is what `plc converge` writes. Each cell is the running average's error after the
last iteration that ended by that time (blank if none had); the last columns give the
iterations done and the compensation hits in the first and last iteration.
"""
import csv
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    times = [float(t) for t in sys.argv[2:]] or [30.0, 120.0, 600.0]
    rows = {}
    with open(sys.argv[1], newline="") as f:
        for row in csv.DictReader(f):
            rows.setdefault(row["config"], []).append(row)
    head = ["config"] + [f"RMS {t:g} s" for t in times] + [f"relMSE {t:g} s" for t in times]
    head += ["iterations", "comp. hits, first / last iteration"]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for name, rs in rows.items():
        def at(t, key):
            done = [r for r in rs if float(r["seconds"]) <= t]
            return f"{float(done[-1][key]):.5f}" if done else ""
        cells = [name] + [at(t, "rms") for t in times] + [at(t, "relmse") for t in times]
        cells.append(rs[-1]["iteration"])
        hits = "" if rs[0].get("compensate") != "1" else f'{rs[0]["compensation_hits"]} / {rs[-1]["compensation_hits"]}'
        cells.append(hits)
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
