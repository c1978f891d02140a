"""hpsim from Python: load YAML netlists, run them, linearize them and run studies.

The work is done by the same C++ library as the ``hpsim`` command (the compiled
``hpsim._hpsim``); this file adds the numpy and pandas conveniences. See docs/python.md.

    import hpsim
    m = hpsim.load("models/quarter_car/proposed_hpd.yaml", set={"k_s": "300 kN/m"})
    r = m.run(t_end="5 s")
    r["sprung_acc"], r.to_pandas(), r.metrics(["rms:sprung_acc"])
"""

import os as _os

from . import _hpsim
from ._hpsim import (
    HpsimError,
    Linearization,
    Mode,
    Model,
    NetlistError,
    Parameter,
    PluginError,
    Result,
    SimulationError,
    list_components,
)

__all__ = [
    "HpsimError",
    "Linearization",
    "Mode",
    "Model",
    "NetlistError",
    "Parameter",
    "PluginError",
    "Result",
    "SimulationError",
    "Study",
    "describe",
    "list_components",
    "load",
    "load_plugin",
    "load_string",
]


def load(path, set=None, *, t_end=None, output_interval=None, max_wall=None, strict=False):
    """Loads the netlist at ``path`` and returns its Model.

    ``set`` maps parameter names to values, exactly as ``hpsim run --set NAME=VALUE``:
    a model parameter (``"k_s"``), a subsystem instance's (``"damper.precharge"``) or a
    component's (``"body.mass"``); a value is netlist text (``"300 kN/m"``) or a number,
    given as its text: SI for a component parameter, while a netlist parameter that
    components read with a unit needs one (``"5e6 Pa"``), as with ``--set``. ``t_end``, ``output_interval`` and ``max_wall`` (seconds, or text with a
    unit) override the netlist's ``simulation:`` settings for every run; ``strict=True``
    stops a run when a variable leaves its physical range. Plugins the netlist names under
    ``plugins:`` are loaded. Raises NetlistError (file, line, column) for any error.
    """
    return _hpsim._load(
        _os.fspath(path),
        set=set,
        t_end=t_end,
        output_interval=output_interval,
        max_wall=max_wall,
        strict=strict,
    )


def load_plugin(path):
    """Loads a component plugin (.so) once, as ``hpsim run --plugin``, and returns the
    component types it adds. Raises PluginError when it is missing, not a plugin or built
    for another ABI."""
    return _hpsim.load_plugin(_os.fspath(path))


def describe(name, markdown=False):
    """The text of ``hpsim describe NAME``: a component type's ports, parameters and
    equations (Markdown with ``markdown=True``), or a subsystem file's (``"x.yaml"``) ports,
    parameters and outputs. Raises KeyError for an unknown type."""
    return _hpsim.describe(_os.fspath(name), markdown)


def load_string(text, path="<string>", set=None, **options):
    """Loads a netlist from ``text``; ``path`` names it in messages and is the folder that
    relative file and subsystem names resolve in. Options as for load()."""
    return _hpsim._load_string(text, _os.fspath(path), set=set, **options)


def _to_pandas(self):
    """The run as a DataFrame: one column per output, indexed by time [s]. The unit of
    each column is in ``df.attrs["units"]`` (and the time's, "s")."""
    import pandas

    frame = pandas.DataFrame(
        {name: self[name] for name in self.names},
        index=pandas.Index(self.time, name="time"),
        copy=False,
    )
    frame.attrs["units"] = dict(self.units, time="s")
    frame.attrs["model"] = self.model_name
    return frame


def _values(self):
    """The outputs as one (rows, outputs) float64 array, columns in ``names`` order (a copy)."""
    import numpy

    return numpy.column_stack([self[name] for name in self.names]) if self.names else numpy.empty(
        (len(self), 0)
    )


def _metrics(self, specs, *, from_=None, period=0.0, velocity=0.34, units=False):
    """Metrics of the run computed as a study computes them (docs/studies.md).

    ``specs`` are ``"statistic:output"`` texts: ``"rms:sprung_acc"``, ``"max:tyre_load"``,
    ``"p95:susp_travel"``, ``"wk_rms:sprung_acc"`` (``"iso2631:sprung_acc"`` is the same:
    ISO 2631-1 Wk-weighted RMS), ``"wk_vdv:sprung_acc"``; loop statistics need
    ``period=`` [s]. ``from_`` starts the window (seconds or text; default t_start).
    Returns ``{spec: value}``, or ``{spec: (value, unit)}`` with ``units=True``.
    """
    if isinstance(specs, str):
        specs = [specs]
    rows = self._metrics(list(specs), from_, period, velocity)
    if units:
        return {spec: (value, unit) for spec, value, unit in rows}
    return {spec: value for spec, value, _ in rows}


def _result_repr(self):
    return "<hpsim.Result {}: {} rows x {} outputs>".format(
        self.model_name, len(self), len(self.names)
    )


def _model_repr(self):
    return "<hpsim.Model {} ({})>".format(self.name, self.file)


def _parameters_table(self):
    """The parameters as a DataFrame indexed by name: value (SI), unit, text, description,
    kind, lower and upper bound."""
    import pandas

    rows = []
    for parameter in self.parameters.values():
        lower, upper = parameter.bounds if parameter.bounds is not None else (None, None)
        rows.append(
            {
                "name": parameter.name,
                "value": parameter.value,
                "unit": parameter.unit,
                "text": parameter.text,
                "description": parameter.description,
                "kind": parameter.kind,
                "lower": lower,
                "upper": upper,
            }
        )
    return pandas.DataFrame(rows).set_index("name")


def _linearization_repr(self):
    return "<hpsim.Linearization: {} states, {} inputs, {} outputs, {} modes>".format(
        len(self.states), len(self.inputs), len(self.outputs), len(self.modes)
    )


def _modes_table(self):
    """The modes as a DataFrame: frequency [Hz], damping ratio, eigenvalue, and the unknown
    that moves most."""
    import pandas

    return pandas.DataFrame(
        [
            {
                "frequency": mode.frequency,
                "damping_ratio": mode.damping_ratio,
                "eigenvalue": mode.eigenvalue,
                "moves_most": mode.participation[0][0] if mode.participation else "",
            }
            for mode in self.modes
        ]
    )


Result.to_pandas = _to_pandas
Result.values = property(_values)
Result.metrics = _metrics
Result.__repr__ = _result_repr
Model.__repr__ = _model_repr
Model.parameters_table = _parameters_table
Linearization.__repr__ = _linearization_repr
Linearization.modes_table = _modes_table


class Study:
    """A study file (docs/studies.md): variants, sweeps, repeats and metrics.

    ``Study(path)`` loads and checks it (NetlistError for any error in it); ``run()`` runs
    its cases like ``hpsim batch`` and returns the summary.
    """

    def __init__(self, path):
        self._study = _hpsim._Study(_os.fspath(path))

    @property
    def name(self):
        """The study's name (its ``study:`` key, or the file's stem)."""
        return self._study.name

    @property
    def file(self):
        return self._study.file

    @property
    def cases(self):
        """The case names, in order: variant, then sweep and repeat values."""
        return self._study.cases

    @property
    def variants(self):
        return self._study.variants

    @property
    def metrics(self):
        """The metric names: the summary's columns."""
        return self._study.metrics

    def run(self, jobs=0, output=None, *, resume=False, strict=False, max_wall=None,
            progress=None, messages=None, quiet=False):
        """Runs every case as ``hpsim batch`` does and returns the summary as a DataFrame.

        ``jobs``: cases at a time (0: all cores). ``output``: the results folder (default
        ``<study name>_results``, as ``hpsim batch``), which gets ``cases/<case>/`` and
        ``summary.csv`` / ``summary.md``; the DataFrame is ``summary.csv``, with the
        folder in ``df.attrs["directory"]`` and the number of failed or missing cases in
        ``df.attrs["failed"]``. ``resume=True`` keeps the cases whose results are
        complete; ``strict`` and ``max_wall`` are ``hpsim batch --strict`` and
        ``--max-wall``.

        ``progress(state)`` is called a few times a second, after each case and once at
        the end, with ``state`` a dict of ``done``, ``failed``, ``total``, ``elapsed`` [s]
        and ``eta`` [s] (None until a case has run). ``messages(line)`` gets each line
        about a single case (a failure, a warning, a case done), which otherwise go to
        stderr; ``quiet=True`` leaves out the lines about cases done and the closing line.
        Both are called from the batch's threads, one call at a time; an exception in one
        stops the batch and is raised here. Ctrl-C stops the batch (KeyboardInterrupt);
        its finished cases stay.
        """
        import pandas

        directory = _os.fspath(output) if output is not None else self.name + "_results"
        status = self._study._run(
            directory, jobs, resume, strict, max_wall, quiet, progress, messages
        )
        summary_path = _os.path.join(directory, "summary.csv")
        if not _os.path.exists(summary_path):
            raise HpsimError("the study wrote no summary (status {})".format(status))
        summary = pandas.read_csv(summary_path)
        summary.attrs["directory"] = directory
        summary.attrs["failed"] = 0 if status == 0 else _failed_cases(directory, self.cases)
        return summary

    def __repr__(self):
        return "<hpsim.Study {}: {} cases>".format(self.name, len(self.cases))


def _failed_cases(directory, cases):
    """Cases without a complete metrics.csv: failed or never run."""
    return sum(
        not _os.path.exists(_os.path.join(directory, "cases", case, "metrics.csv")) for case in cases
    )
