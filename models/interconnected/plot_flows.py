#!/usr/bin/python3
"""Figs. 18 and 19 of the paper: the summed flow into the compression chamber of the
axle 1 left damper against the interconnect orifice flow (Fig. 18) and against the piston
orifice flow (Fig. 19), for HIS, HPIS and proposed HPIS, from the case CSVs of
models/studies/table3_interconnected.yaml.

Usage: plot_flows.py STUDY_RESULTS_DIRECTORY FIG18.png FIG19.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

WINDOW = (6.0, 10.0)  # the last cycles, after the start transient
SYSTEMS = [("his", "HIS"), ("hpis", "HPIS"), ("proposed_hpis", "proposed HPIS")]
LITRES_PER_MINUTE = 60000.0  # m^3/s -> L/min


def read(path):
    with open(path) as handle:
        rows = [r for r in csv.DictReader(handle) if WINDOW[0] <= float(r["time"]) <= WINDOW[1]]
    return {key: [float(r[key]) * LITRES_PER_MINUTE for r in rows] for key in rows[0]}


def plot(directory, against, label, output, title):
    figure, axis = plt.subplots(figsize=(6.5, 4.8))
    for name, legend in SYSTEMS:
        data = read(f"{directory}/cases/{name}/result.csv")
        axis.plot(data["q_compression_1"], data[against], label=legend, linewidth=1.2)
    axis.set_xlabel("sum of flows into the compression chamber, axle 1 left [L/min]")
    axis.set_ylabel(label)
    axis.set_title(title)
    axis.grid(alpha=0.3)
    axis.legend()
    figure.tight_layout()
    figure.savefig(output, dpi=110)


def main():
    directory, fig18, fig19 = sys.argv[1], sys.argv[2], sys.argv[3]
    plot(directory, "q_in2_1", "interconnect orifice flow Q_In2, axle 1 [L/min]", fig18,
         "Compression-chamber flow vs interconnect flow (cf. paper Fig. 18)")
    plot(directory, "q_piston_1", "piston orifice flow, axle 1 left [L/min]", fig19,
         "Compression-chamber flow vs piston-orifice flow (cf. paper Fig. 19)")


if __name__ == "__main__":
    main()
