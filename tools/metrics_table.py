#!/usr/bin/python3
"""Prints a markdown table from several runs' metrics.json files.

usage: metrics_table.py LABEL=DIR [LABEL=DIR ...] --metrics name1,name2,... [--digits 4]
A missing metric or a run that did not finish prints as 'n/a' (see the run's run_summary.json).
"""
import json
import os
import sys


def main(argv):
    runs, metrics, digits = [], [], 4
    args = iter(argv)
    for a in args:
        if a == "--metrics":
            metrics = next(args).split(",")
        elif a == "--digits":
            digits = int(next(args))
        else:
            label, _, path = a.partition("=")
            runs.append((label, path))
    print("| run | " + " | ".join(metrics) + " |")
    print("|---|" + "---|" * len(metrics))
    for label, path in runs:
        try:
            with open(os.path.join(path, "metrics.json")) as f:
                m = json.load(f)
        except OSError:
            m = {}
        done = True
        try:
            with open(os.path.join(path, "run_summary.json")) as f:
                done = json.load(f).get("completed", True)
        except OSError:
            pass
        cells = []
        for name in metrics:
            v = m.get(name)
            cells.append("n/a" if v is None or not done else f"{v:.{digits}g}")
        print(f"| {label}{'' if done else ' (failed)'} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
