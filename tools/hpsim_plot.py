#!/usr/bin/python3
"""Plots hpsim results (CSV files written by `hpsim run`) with matplotlib.

Called by the C++ CLI as `/usr/bin/python3 tools/hpsim_plot.py <kind> ...`:

  time     CSV... --outputs NAME... -o FIG [--labels L...] [--from T] [--to T]
  spectrum CSV... --outputs NAME... -o FIG [--method psd|fft] [--from T] [--to T] [--fmax HZ]
  loop     CSV... -o FIG [--displacement COL] [--velocity COL] [--force COL] [--period T]
  bars     SUMMARY.csv -o FIG [--metrics NAME...]
  tornado  SUMMARY.csv -o FIG [--metrics NAME...] [--top N] [--relative]
  convergence DIR [-o FIG]   (an `hpsim optimize` folder; default FIG: DIR/convergence.png)

Every kind also takes --title TEXT. FIG ends in .png or .svg. Units come from the
sidecar X.units.csv next to X.csv when it exists. Any error prints one line
"hpsim plot: error: ..." to stderr and exits with status 2, leaving no figure behind.
"""
import argparse
import csv
import math
import os
import stat
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")  # no display: the CLI runs us headless
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PROG = "hpsim plot"
FORMATS = (".png", ".svg")


class PlotError(Exception):
    """A user-facing error: reported as one line, exit status 2."""


class Run:
    """One hpsim CSV file: its columns as arrays, their units and a legend label."""

    def __init__(self, path, label=None):
        self.path = path
        self.label = label or os.path.splitext(os.path.basename(path))[0]
        self.names, self.data = read_table(path)
        self.units = read_units(path)
        if self.names[0] != "time":
            raise PlotError(f"{path}: first column is '{self.names[0]}', expected 'time'")

    def column(self, name):
        if name not in self.names:
            raise PlotError(f"{self.path}: no column '{name}' (available: {', '.join(self.names[1:])})")
        return self.data[:, self.names.index(name)]

    def unit(self, name):
        """The column's unit, '' when unknown or dimensionless (hpsim writes '1')."""
        unit = self.units.get(name, "")
        return "" if unit == "1" else unit

    def window(self, start=None, end=None):
        """Row mask for start <= time <= end; an empty window is an error."""
        t = self.data[:, 0]
        mask = np.ones(len(t), bool)
        if start is not None:
            mask &= t >= start
        if end is not None:
            mask &= t <= end
        if mask.sum() < 2:
            raise PlotError(f"{self.path}: empty window: fewer than 2 samples in "
                            f"[{-np.inf if start is None else start:g}, {np.inf if end is None else end:g}] s "
                            f"(file covers [{t[0]:g}, {t[-1]:g}] s)")
        return mask


def labelled(name, unit):
    """'name [unit]', or just 'name' without a unit."""
    return f"{name} [{unit}]" if unit else name


def axis_label(runs, name):
    """Label with the unit of the first run that knows it (some may lack a sidecar)."""
    return labelled(name, common_unit(runs, name))


def common_unit(runs, name):
    return next((run.unit(name) for run in runs if run.unit(name)), "")


def read_table(path):
    """Reads a header line plus numeric rows into (names, 2-D float array)."""
    try:
        with open(path, newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as error:
        raise PlotError(f"cannot read '{path}': {error.strerror}") from None
    rows = [row for row in rows if row]  # tolerate a trailing blank line
    if len(rows) < 2:
        raise PlotError(f"{path}: no data rows")
    names = [name.strip() for name in rows[0]]
    values = np.empty((len(rows) - 1, len(names)))
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(names):
            raise PlotError(f"{path}:{number}: {len(row)} fields, header has {len(names)}")
        try:
            values[number - 2] = [float(field) for field in row]
        except ValueError:
            raise PlotError(f"{path}:{number}: non-numeric value") from None
    return names, values


def read_units(csv_path):
    """The 'name,unit' sidecar (same naming rule as hpsim's recorder); {} if absent."""
    base = csv_path[:-4] if csv_path.endswith(".csv") else csv_path
    try:
        with open(base + ".units.csv", newline="") as handle:
            return {row[0]: row[1] for row in csv.reader(handle) if len(row) >= 2 and row != ["name", "unit"]}
    except OSError:
        return {}


def default_labels(paths):
    """File stems, or the folders' names when the stems are all alike (a study's cases
    are all called result.csv)."""
    stems = [os.path.splitext(os.path.basename(path))[0] for path in paths]
    if len(set(stems)) == len(stems):
        return stems
    return [os.path.basename(os.path.dirname(os.path.abspath(path))) for path in paths]


def load_runs(paths, labels):
    if labels is not None and len(labels) != len(paths):
        raise PlotError(f"--labels: {len(labels)} given for {len(paths)} CSV files")
    return [Run(path, label) for path, label in zip(paths, labels or default_labels(paths))]


def output_target(path):
    """The file a figure for `path` goes to, and whether it is written in place.

    A symbolic link is followed (its target is replaced, the link stays); a character
    device (/dev/null) or FIFO is written directly, since renaming a file over it would
    replace it; any other kind of file is refused. As hpsim's own writer does."""
    target = os.path.realpath(path)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return target, False
    except OSError as error:
        raise PlotError(f"cannot write '{path}': {error.strerror or error}") from None
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return target, True
    if stat.S_ISREG(mode):
        return target, False
    kind = "a folder" if stat.S_ISDIR(mode) else "a socket" if stat.S_ISSOCK(mode) \
        else "a block device" if stat.S_ISBLK(mode) else "not a regular file"
    raise PlotError(f"cannot write '{path}': it is {kind}; an output must be a regular file, "
                    "a character device such as /dev/null, or a FIFO")


def check_output(path):
    """Fails early (before any work) on an unsupported extension, a missing directory or a
    kind of file that is not written."""
    extension = os.path.splitext(path)[1].lower()
    if extension not in FORMATS:
        raise PlotError(f"output '{path}': unsupported extension '{extension}' (use .png or .svg)")
    target, _ = output_target(path)
    directory = os.path.dirname(target)
    if not os.path.isdir(directory):
        raise PlotError(f"output '{path}': directory '{directory}' does not exist")


def save_figure(figure, path, title):
    """Writes to a temporary file beside the target, then renames it into place, so
    readers never see a half-written figure; a device or FIFO is written directly."""
    # A fixed distance from the top, so that tight_layout leaves room for it in a tall
    # figure too (the default 2 % of the height is below the first axes' title there).
    figure.suptitle(title, y=1.0 - 0.15 / figure.get_figheight())
    figure.tight_layout()
    extension = os.path.splitext(path)[1].lower()
    target, in_place = output_target(path)
    try:
        if in_place:
            with open(target, "wb") as handle:
                figure.savefig(handle, dpi=100, format=extension[1:])
            return
        save_replacing(figure, target, extension)
    except OSError as error:
        raise PlotError(f"cannot write '{path}': {error.strerror or error}") from None
    finally:
        plt.close(figure)


def save_replacing(figure, target, extension):
    """The figure in a temporary beside `target`, renamed over it; the temporary is removed
    on any failure. The new file keeps the permissions of the one it replaces."""
    handle, temporary = tempfile.mkstemp(prefix=f".{os.path.basename(target)}.", suffix=extension,
                                         dir=os.path.dirname(target))
    os.close(handle)
    try:
        figure.savefig(temporary, dpi=100, format=extension[1:])
        try:
            mode = stat.S_IMODE(os.stat(target).st_mode)
        except FileNotFoundError:
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask  # mkstemp creates 0600; give normal permissions
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        os.unlink(temporary)
        raise


def subplot_grid(count, width=9.0, height=2.8, columns=1):
    """A figure with `count` axes in a grid; unused cells are hidden."""
    rows = math.ceil(count / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(width, 1.0 + height * rows), squeeze=False)
    for axis in axes.flat[count:]:
        axis.set_visible(False)
    return figure, list(axes.flat[:count])


def plot_time(args):
    """Time responses: one subplot per output, one line per run."""
    runs = load_runs(args.csv, args.labels)
    figure, axes = subplot_grid(len(args.outputs))
    for axis, name in zip(axes, args.outputs):
        for run in runs:
            mask = run.window(args.start, args.end)
            axis.plot(run.column("time")[mask], run.column(name)[mask], label=run.label)
        axis.set_ylabel(axis_label(runs, name))
        axis.set_title(name)
    axes[-1].set_xlabel("time [s]")  # hpsim writes SI
    finish_axes(axes)
    save_figure(figure, args.output, args.title or "Time response")


def uniform_samples(run, name, mask):
    """Signal and sample rate of a window; the last step may be short (t_end need not
    be a multiple of the output interval), anything else non-uniform is an error."""
    t, x = run.column("time")[mask], run.column(name)[mask]
    steps = np.diff(t)
    step = float(np.median(steps))
    if len(steps) > 1 and steps[-1] < step * 0.99:
        t, x, steps = t[:-1], x[:-1], steps[:-1]
    if step <= 0 or np.any(np.abs(steps - step) > 0.01 * step):
        raise PlotError(f"{run.path}: samples are not uniformly spaced (needed for a spectrum)")
    if len(x) < 16:
        raise PlotError(f"{run.path}: only {len(x)} samples in the window, need at least 16 for a spectrum")
    if not np.all(np.isfinite(x)):
        raise PlotError(f"{run.path}: column '{name}' has non-finite values in the window")
    return x, 1.0 / step


def welch_psd(x, fs):
    """One-sided PSD by Welch's method: Hann window, 50 % overlap, segments of the power
    of two nearest n/8 (variance reduction vs. resolution), mean removed per segment."""
    length = min(2 ** round(math.log2(max(len(x) / 8, 8))), len(x))
    window = np.hanning(length + 1)[:-1]  # periodic Hann, as for spectral analysis
    starts = range(0, len(x) - length + 1, length // 2)
    segments = np.array([x[s:s + length] - x[s:s + length].mean() for s in starts])
    power = np.abs(np.fft.rfft(segments * window, axis=1)) ** 2
    psd = power.mean(axis=0) / (fs * np.sum(window ** 2))
    psd[1:-1 if length % 2 == 0 else None] *= 2  # fold negative frequencies (not DC/Nyquist)
    return np.fft.rfftfreq(length, 1.0 / fs), psd


def fft_magnitude(x, fs):
    """Single-sided amplitude spectrum, scaled so a sine of amplitude A peaks near A."""
    spectrum = np.abs(np.fft.rfft(x - x.mean())) / len(x)
    spectrum[1:-1 if len(x) % 2 == 0 else None] *= 2
    return np.fft.rfftfreq(len(x), 1.0 / fs), spectrum


def psd_unit(unit):
    """unit^2/Hz, parenthesised when the unit is compound (m/s^2 -> (m/s^2)^2/Hz)."""
    if not unit:
        return "1/Hz"
    return f"({unit})^2/Hz" if any(c in unit for c in "/*^ ") else f"{unit}^2/Hz"


def plot_spectrum(args):
    """Frequency responses: PSD (log y) or FFT magnitude, one subplot per output."""
    runs = load_runs(args.csv, args.labels)
    figure, axes = subplot_grid(len(args.outputs))
    for axis, name in zip(axes, args.outputs):
        for run in runs:
            x, fs = uniform_samples(run, name, run.window(args.start, args.end))
            f, y = (welch_psd if args.method == "psd" else fft_magnitude)(x, fs)
            keep = (f > 0) & (f <= (args.fmax if args.fmax else np.inf))  # DC is 0 after mean removal
            axis.plot(f[keep], y[keep], label=run.label)
        if args.method == "psd":
            axis.set_yscale("log")
            axis.set_ylabel("PSD " + labelled(name, psd_unit(common_unit(runs, name))))
        else:
            axis.set_ylabel("|FFT| " + axis_label(runs, name))
        axis.set_title(name)
    axes[-1].set_xlabel("frequency [Hz]")
    finish_axes(axes)
    default = "Power spectral density (Welch)" if args.method == "psd" else "Single-sided FFT magnitude"
    save_figure(figure, args.output, args.title or default)


def plot_loop(args):
    """Damper F-V and F-D loops over the last --period seconds of each run."""
    runs = load_runs(args.csv, args.labels)
    figure, (fv, fd) = subplot_grid(2, width=11, height=4.2, columns=2)
    for run in runs:
        t = run.column("time")
        mask = run.window(t[-1] - args.period if args.period else None, None)
        force = run.column(args.force)[mask]
        fv.plot(run.column(args.velocity)[mask], force, label=run.label)
        fd.plot(run.column(args.displacement)[mask], force, label=run.label)
    fv.set(title="Force-velocity", xlabel=axis_label(runs, args.velocity))
    fd.set(title="Force-displacement", xlabel=axis_label(runs, args.displacement))
    for axis in (fv, fd):
        axis.set_ylabel(axis_label(runs, args.force))
    finish_axes([fv, fd])
    span = f"last {args.period:g} s" if args.period else "whole run"
    save_figure(figure, args.output, args.title or f"Damper loops ({span})")


# The columns of a sensitivity study's summary.csv (study/sensitivity.cpp).
SENSITIVITY_COLUMNS = ["metric", "unit", "parameter", "nominal", "low", "high", "baseline",
                       "value_low", "value_high", "change_low", "change_high", "change_low_pct",
                       "change_high_pct", "swing", "swing_pct"]


def read_summary(path):
    """The rows of a study's summary.csv (blank lines dropped)."""
    try:
        with open(path, newline="") as handle:
            return [row for row in csv.reader(handle) if row]
    except OSError as error:
        raise PlotError(f"cannot read '{path}': {error.strerror}") from None


def is_sensitivity_summary(rows):
    return bool(rows) and rows[0][:len(SENSITIVITY_COLUMNS)] == SENSITIVITY_COLUMNS


def number(text, path, line):
    """A summary cell as a float: 'n/a' (a case without a result) is NaN."""
    if text == "n/a":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise PlotError(f"{path}:{line}: '{text}' is not a number") from None


def plot_bars(args):
    """Study summary: one subplot per metric, one bar per variant, values on the bars."""
    rows = read_summary(args.summary)
    if is_sensitivity_summary(rows):
        raise PlotError(f"{args.summary}: a sensitivity study's summary: draw it with "
                        "`hpsim plot tornado`")
    if len(rows) < 2 or rows[0][:2] != ["metric", "unit"]:
        raise PlotError(f"{args.summary}: expected a header 'metric,unit,<variants>...' and data rows")
    header = rows[0]
    # improvement_<variant>_pct columns are derived percentages, not variants.
    variants = [i for i, name in enumerate(header[2:], 2)
                if not (name.startswith("improvement_") and name.endswith("_pct"))]
    if not variants:
        raise PlotError(f"{args.summary}: no variant columns")
    table = {row[0]: row for row in rows[1:]}
    metrics = args.metrics or list(table)
    for metric in metrics:
        if metric not in table:
            raise PlotError(f"{args.summary}: no metric '{metric}' (available: {', '.join(table)})")
    figure, axes = subplot_grid(len(metrics), width=4.2 * min(3, len(metrics)), height=3.4,
                                columns=min(3, len(metrics)))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for axis, metric in zip(axes, metrics):
        row = table[metric]
        try:  # an empty cell is a missing value: no bar, labelled n/a
            values = [float(row[i]) if i < len(row) and row[i].strip() else math.nan for i in variants]
        except ValueError:
            raise PlotError(f"{args.summary}: metric '{metric}' has a non-numeric value") from None
        names = [header[i] for i in variants]
        # A NaN bar would drop its category from the axis; draw it as 0 labelled n/a.
        heights = [0.0 if math.isnan(v) else v for v in values]
        bars = axis.bar(names, heights, color=[colors[k % len(colors)] for k in range(len(names))])
        axis.bar_label(bars, labels=["n/a" if math.isnan(v) else f"{v:.3g}" for v in values], fontsize=8)
        axis.margins(y=0.15)  # headroom so the value labels stay inside the axes
        axis.set_title(metric)
        axis.set_ylabel(labelled(metric, "" if row[1] == "1" else row[1]))
        axis.tick_params(axis="x", labelrotation=30)
        axis.grid(axis="y", alpha=0.3)
    save_figure(figure, args.output, args.title or f"Study summary: {os.path.basename(args.summary)}")


def plot_tornado(args):
    """Sensitivity summary: one chart per metric, a horizontal bar per parameter from the
    baseline to the metric at its low and at its high value, largest swing on top."""
    rows = read_summary(args.summary)
    if not is_sensitivity_summary(rows):
        raise PlotError(f"{args.summary}: not a sensitivity summary (expected the header "
                        f"'{','.join(SENSITIVITY_COLUMNS[:6])},...' that `hpsim batch` writes for "
                        "a 'kind: sensitivity' study)")
    column = {name: i for i, name in enumerate(rows[0])}
    by_metric = {}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(rows[0]):
            raise PlotError(f"{args.summary}:{line}: {len(row)} fields, header has {len(rows[0])}")
        by_metric.setdefault(row[0], []).append((line, row))
    if not by_metric:
        raise PlotError(f"{args.summary}: no data rows")
    metrics = args.metrics or list(by_metric)
    for metric in metrics:
        if metric not in by_metric:
            raise PlotError(f"{args.summary}: no metric '{metric}' (available: {', '.join(by_metric)})")
    shown = max(len(by_metric[metric][:args.top]) for metric in metrics)
    figure, axes = subplot_grid(len(metrics), width=9.0, height=0.9 + 0.55 * shown)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for axis, metric in zip(axes, metrics):
        entries = by_metric[metric][:args.top]  # the summary lists them largest swing first
        unit = "" if entries[0][1][column["unit"]] == "1" else entries[0][1][column["unit"]]
        baseline = number(entries[0][1][column["baseline"]], args.summary, entries[0][0])
        centre = 0.0 if args.relative else baseline
        labels = []
        for position, (line, row) in enumerate(entries):
            y = len(entries) - 1 - position
            parameter = row[column["parameter"]]
            labels.append(f"{parameter}\n{row[column['low']]} / {row[column['high']]}")
            sides = []
            for side, color in (("low", colors[0]), ("high", colors[1])):
                change = number(row[column[f"change_{side}"]], args.summary, line)
                percent = number(row[column[f"change_{side}_pct"]], args.summary, line)
                sides.append((side, color, percent if args.relative else change, percent))
            # The longer bar first, so that a shorter one on the same side stays visible;
            # the shorter one's change is then named at the end of the longer one.
            ordered = sorted(sides, key=lambda s: -abs(np.nan_to_num(s[2])))
            same_side = not any(math.isnan(s[2]) for s in sides) and sides[0][2] * sides[1][2] >= 0
            for index, (side, color, width, percent) in enumerate(ordered):
                if math.isnan(width):
                    axis.text(centre, y, f"{side} n/a ", va="center", ha="right", fontsize=7)
                    continue
                bar = axis.barh(y, width, left=centre, height=0.6, color=color,
                                label=side, edgecolor="black", linewidth=0.5)
                bar.patches[0].set_gid(f"tornado|{metric}|{parameter}|{side}")
                if same_side and index == 1:
                    continue
                note = "n/a" if math.isnan(percent) else f"{percent:+.2f} %"
                if same_side:
                    other = ordered[1]
                    note += f" ({other[0]} {other[3]:+.2f} %)"
                axis.text(centre + width, y, f" {note} ", va="center", fontsize=7,
                          ha="left" if width >= 0 else "right")
        axis.axvline(centre, color="black", linewidth=1.0)
        axis.set_yticks(range(len(entries) - 1, -1, -1), labels, fontsize=8)
        axis.margins(x=0.25)  # room for the labels at the bars' ends
        axis.grid(axis="x", alpha=0.3)
        if args.relative:
            axis.set_xlabel(f"change of {metric} from the baseline [%]")
        else:
            axis.set_xlabel(labelled(metric, unit))
        axis.set_title(f"{metric}: baseline {baseline:.4g}{' ' + unit if unit else ''}")
        handles, names = axis.get_legend_handles_labels()
        unique = dict(zip(names, handles))
        axis.legend([unique[name] for name in ("low", "high") if name in unique],
                    [f"at the {name} value" for name in ("low", "high") if name in unique],
                    fontsize=8, loc="best")
    save_figure(figure, args.output, args.title or f"Sensitivity: {os.path.basename(args.summary)}")


# The columns of an optimization's history.csv (study/optimize.cpp) around the variables
# and metrics.
HISTORY_FIRST = ["evaluation", "run", "start"]
HISTORY_LAST = ["objective", "violation", "feasible", "best_so_far", "wall_time", "source", "case"]


def plot_convergence(args):
    """An optimization's history: the objective of each evaluation (filled: feasible,
    open: infeasible, x: failed, drawn at the top) and each run's best feasible so far;
    below it, the largest constraint violation of each evaluation when any is violated."""
    path = os.path.join(args.folder, "history.csv")
    rows = read_summary(path)
    if not rows or rows[0][:3] != HISTORY_FIRST or rows[0][-len(HISTORY_LAST):] != HISTORY_LAST:
        raise PlotError(f"{path}: not the history of `hpsim optimize` (expected the header "
                        f"'{','.join(HISTORY_FIRST)},...,{','.join(HISTORY_LAST)}')")
    header = rows[0]
    column = {name: i for i, name in enumerate(header)}
    data = rows[1:]
    if not data:
        raise PlotError(f"{path}: no evaluations")
    for line, row in enumerate(data, start=2):
        if len(row) != len(header):
            raise PlotError(f"{path}:{line}: {len(row)} fields, header has {len(header)}")

    def values(name):
        return [math.nan if row[column[name]] == "" else number(row[column[name]], path, line)
                for line, row in enumerate(data, start=2)]

    # The objective's own column: the metric whose every value the objective column repeats.
    objective_index = column["objective"]
    name = next((header[i] for i in range(3, objective_index)
                 if all(row[i] == row[objective_index] for row in data)), "objective")
    unit = read_units(path).get("objective", "")
    unit = "" if unit == "1" else unit
    evaluation, objective, best, violation = (values(n) for n in ("evaluation", "objective", "best_so_far", "violation"))
    status = [row[column["feasible"]] for row in data]
    runs = [row[column["run"]] for row in data]
    constrained = any(v > 0 for v in violation if not math.isnan(v))
    figure, axes = subplot_grid(2 if constrained else 1, width=9.0, height=3.2)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    finite = [v for v in objective if not math.isnan(v)]
    top = max(finite) if finite else 1.0
    for count, run in enumerate(dict.fromkeys(runs)):
        color = colors[count % len(colors)]
        mine = [i for i, r in enumerate(runs) if r == run]
        for kind, style in (("yes", {}), ("no", {"markerfacecolor": "none"})):
            chosen = [i for i in mine if status[i] == kind]
            axes[0].plot([evaluation[i] for i in chosen], [objective[i] for i in chosen], "o",
                         color=color, markersize=4, **style)
        gone = [i for i in mine if status[i] == "failed"]
        if gone:
            axes[0].plot([evaluation[i] for i in gone], [top] * len(gone), "x", color="red", markersize=6)
        line, = axes[0].plot([evaluation[i] for i in mine], [best[i] for i in mine], "-",
                             drawstyle="steps-post", color=color, label=f"run {run}: best feasible so far")
        line.set_gid(f"convergence|best|{run}")
        if constrained:
            axes[1].plot([evaluation[i] for i in mine], [violation[i] for i in mine], "o-",
                         color=color, markersize=3, label=f"run {run}")
    axes[0].set_ylabel(labelled(name, unit))
    axes[0].set_title(f"{name} per evaluation (filled: feasible, open: infeasible, x: failed)")
    axes[0].legend(fontsize=8)
    axes[0].grid(True, alpha=0.3)
    if constrained:
        axes[1].set_ylabel("largest violation\n(fraction of the limit)")
        axes[1].axhline(0.0, color="black", linewidth=0.8)
        axes[1].set_title("constraint violation per evaluation")
        axes[1].grid(True, alpha=0.3)
    axes[-1].set_xlabel("evaluation")
    save_figure(figure, args.output,
                args.title or f"Convergence: {os.path.basename(os.path.normpath(args.folder))}")


def finish_axes(axes):
    for axis in axes:
        axis.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)  # runs share colours across subplots: one legend suffices


class Parser(argparse.ArgumentParser):
    """argparse with hpsim's one-line error format (and its exit status 2)."""

    def error(self, message):
        raise PlotError(message)


def build_parser():
    parser = Parser(prog=PROG, description="Plot hpsim CSV results (PNG or SVG).")
    kinds = parser.add_subparsers(dest="kind", required=True, metavar="KIND", parser_class=Parser)

    def common(sub, many=True):
        if many:
            sub.add_argument("csv", nargs="+", metavar="CSV", help="hpsim result files (one per run)")
            sub.add_argument("--labels", nargs="+", metavar="L", help="legend labels (default: file stems, or folder names if the stems repeat)")
        sub.add_argument("-o", "--output", required=True, metavar="FIG", help="output figure (.png or .svg)")
        sub.add_argument("--title", help="figure title")

    sub = kinds.add_parser("time", help="time responses of outputs across runs")
    common(sub)
    sub.add_argument("--outputs", nargs="+", required=True, metavar="NAME", help="columns to plot")
    sub.add_argument("--from", dest="start", type=float, metavar="T", help="start time [s]")
    sub.add_argument("--to", dest="end", type=float, metavar="T", help="end time [s]")
    sub.set_defaults(run=plot_time)

    sub = kinds.add_parser("spectrum", help="PSD (Welch) or FFT magnitude of outputs")
    common(sub)
    sub.add_argument("--outputs", nargs="+", required=True, metavar="NAME", help="columns to analyse")
    sub.add_argument("--method", choices=("psd", "fft"), default="psd", help="default: psd")
    sub.add_argument("--from", dest="start", type=float, metavar="T", help="start time [s] (skip transients)")
    sub.add_argument("--to", dest="end", type=float, metavar="T", help="end time [s]")
    sub.add_argument("--fmax", type=float, metavar="HZ", help="highest frequency shown")
    sub.set_defaults(run=plot_spectrum)

    sub = kinds.add_parser("loop", help="damper force-velocity and force-displacement loops")
    common(sub)
    sub.add_argument("--displacement", default="displacement", metavar="COL")
    sub.add_argument("--velocity", default="velocity", metavar="COL")
    sub.add_argument("--force", default="force", metavar="COL")
    sub.add_argument("--period", type=float, metavar="T", help="plot the last T seconds (default: all)")
    sub.set_defaults(run=plot_loop)

    sub = kinds.add_parser("bars", help="bar chart of a study summary CSV")
    sub.add_argument("summary", metavar="SUMMARY.csv")
    common(sub, many=False)
    sub.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to show (default: all)")
    sub.set_defaults(run=plot_bars)

    sub = kinds.add_parser("tornado", help="tornado chart of a sensitivity study's summary CSV")
    sub.add_argument("summary", metavar="SUMMARY.csv")
    common(sub, many=False)
    sub.add_argument("--metrics", nargs="+", metavar="NAME", help="metrics to show (default: all)")
    sub.add_argument("--top", type=int, metavar="N", help="only the N parameters of largest swing")
    sub.add_argument("--relative", action="store_true",
                     help="changes in %% of the baseline instead of the metric's values")
    sub.set_defaults(run=plot_tornado)

    sub = kinds.add_parser("convergence", help="objective and constraint violation per evaluation of `hpsim optimize`")
    sub.add_argument("folder", metavar="DIR", help="the results folder of `hpsim optimize` (its history.csv)")
    sub.add_argument("-o", "--output", metavar="FIG", help="output figure (.png or .svg; default: DIR/convergence.png)")
    sub.add_argument("--title", help="figure title")
    sub.set_defaults(run=plot_convergence)
    return parser


def validate(args):
    """Option checks argparse cannot express; run before reading any data."""
    if args.kind == "convergence":
        if not os.path.isfile(os.path.join(args.folder, "history.csv")):
            raise PlotError(f"'{args.folder}' holds no history.csv: give the results folder of "
                            "`hpsim optimize`")
        if args.output is None:
            args.output = os.path.join(args.folder, "convergence.png")
    check_output(args.output)
    flags = {"start": "--from", "end": "--to", "fmax": "--fmax", "period": "--period"}
    for option, flag in flags.items():
        value = getattr(args, option, None)
        if value is not None and not math.isfinite(value):
            raise PlotError(f"{flag}: must be finite")
    if getattr(args, "start", None) is not None and getattr(args, "end", None) is not None \
            and args.start >= args.end:
        raise PlotError(f"--from {args.start:g} must be less than --to {args.end:g}")
    for option in ("fmax", "period", "top"):
        if getattr(args, option, None) is not None and getattr(args, option) <= 0:
            raise PlotError(f"--{option}: must be positive")


def main(argv=None):
    try:
        args = build_parser().parse_args(argv)
        validate(args)
        args.run(args)
    except PlotError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
