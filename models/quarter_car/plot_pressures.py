#!/usr/bin/python3
"""Fig. 8 of the paper: chamber and gas pressures of the hydro-pneumatic and the proposed
damper in the quarter car, from the CSVs written by reproduce.sh.

Usage: plot_pressures.py CSV_DIRECTORY OUTPUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

WINDOW = (2.0, 4.0)


def read(path):
    with open(path) as handle:
        rows = [r for r in csv.DictReader(handle) if WINDOW[0] <= float(r["time"]) <= WINDOW[1]]
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def main():
    directory, output = sys.argv[1], sys.argv[2]
    figure, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for axis, (name, title) in zip(axes, [("hydro_pneumatic", "hydro-pneumatic (no check valves)"),
                                           ("proposed_hpd", "proposed HPD")]):
        data = read(f"{directory}/{name}.csv")
        t = data["time"]
        for key, label, style in [("p_rebound", "P1 rebound chamber", "-"),
                                  ("p_compression", "P2 compression chamber", "-"),
                                  ("p_gas_rebound", "Pgr upper gas", "--"),
                                  ("p_gas_compression", "Pgc lower gas", "--")]:
            axis.plot(t, [p * 1e-6 for p in data[key]], style, label=label, lw=1)
        axis.set_title(title)
        axis.set_xlabel("time [s]")
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("absolute pressure [MPa]")
    axes[1].legend(fontsize=8)
    figure.suptitle("Quarter car on the random-step road: chamber and gas pressures (paper Fig. 8)")
    figure.tight_layout()
    figure.savefig(output, dpi=90)


if __name__ == "__main__":
    main()
