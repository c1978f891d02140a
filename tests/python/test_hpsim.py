"""The Python package against the CLI: the same library must give the same numbers, errors
and summaries, whichever way it is called."""

import _thread
import os
import pathlib
import re
import threading
import time

import numpy
import pandas
import pytest

import hpsim
from conftest import CLI, GAIN_PLUGIN, QUARTER_CAR, SOURCE, read_csv_columns, run_cli

# Short runs: the quarter car records at 1 ms, so 0.5 s is 501 rows and a few road steps.
T_END = "0.5 s"


def assert_bitwise_equal(result, columns):
    """Every output of `result` has exactly the doubles of the CLI's CSV `columns`."""
    assert list(columns) == ["time"] + result.names
    for name, values in columns.items():
        ours = result[name]
        assert ours.shape == (len(values),), name
        # Bit for bit: the CSV's numbers read back as the doubles the CLI wrote.
        assert numpy.array_equal(ours, numpy.array(values, dtype=numpy.float64)), name


def test_a_run_equals_the_cli_csv_bit_for_bit(cli_run):
    result = hpsim.load(QUARTER_CAR).run(t_end=T_END)
    assert_bitwise_equal(result, cli_run(QUARTER_CAR, "--t-end", T_END))
    # Not a trivial run: the body moves and the damper works.
    assert numpy.ptp(result["sprung_acc"]) > 0.1


def test_set_equals_the_cli_set(cli_run):
    overrides = {"k_s": "300 kN/m", "road.seed": 3, "damper.precharge": "4 MPa"}
    model = hpsim.load(QUARTER_CAR, set=overrides)
    cli = cli_run(
        QUARTER_CAR, "--t-end", T_END, "--set", "k_s=300 kN/m", "--set", "road.seed=3",
        "--set", "damper.precharge=4 MPa",
    )
    assert_bitwise_equal(model.run(t_end=T_END), cli)
    # The same overrides given to one run only.
    assert_bitwise_equal(hpsim.load(QUARTER_CAR).run(t_end=T_END, set=overrides), cli)
    # And the model reports the values it was given, in SI.
    parameters = model.parameters
    assert parameters["k_s"].value == 300e3 and parameters["k_s"].unit == "N/m"
    assert parameters["k_s"].text == "300 kN/m" and parameters["k_s"].kind == "model"
    assert parameters["damper.precharge"].value == 4e6
    assert parameters["spring.stiffness"].value == 300e3
    assert parameters["road.seed"].value == 3


def test_parameters_carry_units_descriptions_and_bounds():
    parameters = hpsim.load(QUARTER_CAR).parameters
    m_s = parameters["m_s"]
    assert (m_s.value, m_s.unit, m_s.description) == (2100.0, "kg", "sprung mass")
    assert parameters["damper.precharge"].description == "paper: P_a"
    mass = parameters["body.mass"]
    assert mass.value == 2100.0 and mass.unit == "kg" and mass.kind == "component"
    assert mass.bounds == (0.0, float("inf")) and mass.description
    table = hpsim.load(QUARTER_CAR).parameters_table()
    assert table.loc["k_s", "value"] == 102600.0


def test_outputs_and_result_arrays_have_the_right_shape_and_dtype():
    model = hpsim.load(QUARTER_CAR)
    assert list(model.outputs)[:3] == ["sprung_acc", "sprung_disp", "susp_travel"]
    assert model.outputs["sprung_acc"] == "m/s^2" and model.outputs["p_rebound"] == "Pa"
    result = model.run(t_end=T_END, output_interval="10 ms")
    rows = 51  # 0 .. 0.5 s every 10 ms
    assert result.time.dtype == numpy.float64 and result.time.shape == (rows,)
    assert len(result) == rows
    numpy.testing.assert_allclose(result.time, numpy.arange(rows) * 0.01, rtol=0, atol=1e-12)
    column = result["sprung_acc"]
    assert column.dtype == numpy.float64 and column.shape == (rows,)
    assert not column.flags.writeable
    # No copy: each access shows the same memory.
    assert numpy.shares_memory(result["sprung_acc"], column)
    assert result.values.shape == (rows, len(model.outputs))
    assert numpy.array_equal(result.values[:, 0], column)
    with pytest.raises(KeyError, match="sprung_acx.*did you mean 'sprung_acc'"):
        result["sprung_acx"]

    frame = result.to_pandas()
    assert frame.index.name == "time" and list(frame.columns) == result.names
    assert frame.shape == (rows, len(model.outputs))
    assert frame.attrs["units"]["susp_travel"] == "m" and frame.attrs["units"]["time"] == "s"
    assert numpy.array_equal(frame["sprung_acc"].to_numpy(), column)

    stats = result.stats
    assert stats["steps"] > 0 and stats["events"] >= 0 and stats["unknowns"] == 14
    assert stats["residual_evaluations"] >= stats["steps"] and stats["wall_time"] > 0
    assert stats["trimmed"]["spring.preload"] < 0


def test_metrics_are_the_study_statistics_of_the_recorded_rows():
    result = hpsim.load(QUARTER_CAR).run(t_end=T_END)
    values = result.metrics(["rms:sprung_acc", "max:tyre_load", "iso2631:sprung_acc",
                             "wk_rms:sprung_acc"], units=True)
    acceleration = result["sprung_acc"]
    # The RMS over every recorded sample, to rounding.
    assert values["rms:sprung_acc"][0] == pytest.approx(
        numpy.sqrt(numpy.mean(acceleration**2)), rel=1e-12)
    assert values["max:tyre_load"] == (result["tyre_load"].max(), "N")
    assert values["iso2631:sprung_acc"] == values["wk_rms:sprung_acc"]
    # A window that starts later holds only its samples.
    later = result.metrics("rms:sprung_acc", from_="0.25 s")["rms:sprung_acc"]
    window = acceleration[result.time >= 0.25 - 1e-12]
    assert later == pytest.approx(numpy.sqrt(numpy.mean(window**2)), rel=1e-12)
    with pytest.raises(ValueError, match="unknown statistic 'rmss'"):
        result.metrics(["rmss:sprung_acc"])
    with pytest.raises(ValueError, match="records no output 'nothing'"):
        result.metrics(["rms:nothing"])


def netlist_error_location(stderr):
    """file, line and column of the CLI's "hpsim: error: FILE:LINE:COLUMN: ..." line."""
    match = re.match(r"hpsim: error: (.+?):(\d+):(\d+): ", stderr)
    assert match, stderr
    return match.group(1), int(match.group(2)), int(match.group(3))


def test_netlist_errors_carry_the_cli_message_and_location(tmp_path):
    netlist = tmp_path / "broken.yaml"
    netlist.write_text(
        "components:\n"
        "  body: {type: translational.mass, mass: 2 kg}\n"
        "  spring: {type: translational.sprign, stiffness: 1 kN/m}\n"
    )
    with pytest.raises(hpsim.NetlistError) as caught:
        hpsim.load(netlist)
    error = caught.value
    cli = run_cli("check", netlist, check=False)
    assert cli.returncode == 1
    assert cli.stderr == "hpsim: error: {}\n".format(error)
    assert (error.file, error.line, error.column) == netlist_error_location(cli.stderr)
    assert (error.file, error.line) == (str(netlist), 3)
    assert "did you mean 'translational.spring'" in str(error)
    assert str(error).endswith(error.reason)

    # A bad value given with set= is located at the override, as --set is.
    with pytest.raises(hpsim.NetlistError) as caught:
        hpsim.load(QUARTER_CAR, set={"k_s": "300 kg"})
    cli = run_cli("check", QUARTER_CAR, "--set", "k_s=300 kg", check=False)
    assert cli.stderr == "hpsim: error: {}\n".format(caught.value)
    with pytest.raises(hpsim.NetlistError, match="no parameter 'k_z'.*did you mean 'k_s'") as caught:
        hpsim.load(QUARTER_CAR, set={"k_z": 1})
    assert caught.value.file == "--set k_z=1" and caught.value.line == 0
    with pytest.raises(hpsim.NetlistError):
        hpsim.load_string("components: {a: {type: nothing.here}}\n", "inline.yaml")


def test_simulation_errors_carry_time_and_culprits(tmp_path):
    netlist = tmp_path / "too_much_work.yaml"
    netlist.write_text(
        "components:\n"
        "  supply:  {type: hydraulic.pressure_source, pressure: 100 bar}\n"
        "  orifice: {type: hydraulic.turbulent_orifice, diameter: 1 mm}\n"
        "  chamber: {type: hydraulic.volume, volume: 1 L, p0: 1 bar}\n"
        "connections:\n  - [supply.a, orifice.a]\n  - [orifice.b, chamber.a]\n"
        "simulation: {t_end: 1 s, output_interval: 0.5 s, max_steps: 5}\n"
    )
    with pytest.raises(hpsim.SimulationError) as caught:
        hpsim.load(netlist).run()
    error = caught.value
    cli = run_cli("run", netlist, "-o", tmp_path / "out.csv", check=False)
    assert cli.stderr == "hpsim: error: {}\n".format(error)
    assert "IDA_TOO_MUCH_WORK" in str(error)
    stated = float(re.search(r"failed at t = (\S+) s", str(error)).group(1))
    assert error.time == pytest.approx(stated, rel=1e-8) and 0 < error.time < 1
    # The culprits are the unknowns the message lists by their weighted local errors.
    listed = str(error).split("largest weighted local errors:\n")[1].split("\nhint")[0]
    names = [re.match(r"\s+\S+  (.+?)(?: \(component '.*'\))? = ", line).group(1)
             for line in listed.splitlines() if line.startswith("    ")]
    assert error.culprits == names and "pressure at orifice.b, chamber.a" in names
    assert isinstance(error, hpsim.HpsimError) and isinstance(error, RuntimeError)


def test_a_plugin_component_runs(tmp_path):
    assert hpsim.load_plugin(GAIN_PLUGIN) == ["plugintest.gain"]
    assert "plugintest.gain" in hpsim.list_components()
    assert "y = gain * u" in hpsim.describe("plugintest.gain")
    # A netlist that names the plugin itself, relative to its folder.
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "gain.so").symlink_to(GAIN_PLUGIN)
    netlist = tmp_path / "gain.yaml"
    netlist.write_text(
        "plugins: [lib/gain.so]\n"
        "components:\n"
        "  wave: {type: signal.sine, amplitude: 1, frequency: 1 Hz}\n"
        "  double: {type: plugintest.gain, gain: 2}\n"
        "connections:\n  - [wave.y, double.u]\n"
        "outputs: {wave: wave.y, doubled: double.y}\n"
        "simulation: {t_end: 1 s, output_interval: 0.01 s}\n"
    )
    result = hpsim.load(netlist).run()
    numpy.testing.assert_allclose(result["doubled"], 2 * result["wave"], rtol=0, atol=1e-9)
    numpy.testing.assert_allclose(result["wave"], numpy.sin(2 * numpy.pi * result.time), atol=1e-6)
    with pytest.raises(hpsim.PluginError, match="no such file"):
        hpsim.load_plugin(tmp_path / "missing.so")


def test_describe_and_list_are_the_cli_text():
    assert hpsim.describe("hydraulic.check_valve") == run_cli("describe", "hydraulic.check_valve").stdout
    listed = run_cli("list").stdout
    for name, sentence in hpsim.list_components().items():
        if name.startswith("plugintest."):
            continue
        assert "{:<34} {}".format(name, sentence) in listed
    with pytest.raises(KeyError, match="did you mean 'hydraulic.check_valve'"):
        hpsim.describe("hydraulic.check_valv")


def test_linearize_gives_the_cli_modes_and_state_space():
    lin = hpsim.load(SOURCE / "models" / "quarter_car" / "linear.yaml").linearize()
    n = len(lin.states)
    assert lin.A.shape == (n, n) and lin.A.dtype == numpy.float64
    assert lin.B.shape == (n, 0) and lin.C.shape == (len(lin.outputs), n)
    assert lin.D.shape == (len(lin.outputs), 0)
    # The eigenvalues of A are the modes' (each complex pair listed once, Im > 0).
    eigenvalues = numpy.linalg.eigvals(lin.A)
    for mode in lin.modes:
        distance = numpy.min(numpy.abs(eigenvalues - mode.eigenvalue))
        assert distance < 1e-6 * max(1.0, abs(mode.eigenvalue))
    cli = run_cli("linearize", SOURCE / "models" / "quarter_car" / "linear.yaml").stdout
    listed = [float(line.split("|")[1]) for line in cli.splitlines()
              if re.match(r"\| [0-9.]+ \|", line)]
    shown = [mode.frequency for mode in lin.modes if abs(mode.eigenvalue) >= 1e-3]
    assert listed == [float("{:.4g}".format(f)) for f in shown]


def test_two_threads_run_in_parallel_and_give_the_same_numbers():
    model = hpsim.load(QUARTER_CAR, t_end="10 s")
    start = time.perf_counter()
    alone = model.run()
    single = time.perf_counter() - start
    results = [None, None]

    def run(index):
        results[index] = model.run()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    start = time.perf_counter()
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    both = time.perf_counter() - start
    for result in results:
        for name in alone.names:
            assert numpy.array_equal(result[name], alone[name]), name
    # A measurement, not a check: the machine is shared.
    print("\none run {:.3f} s, two runs in two threads {:.3f} s ({:.2f}x one run; {} cores)".format(
        single, both, both / single, os.cpu_count()))


def test_keyboard_interrupt_stops_a_run_cleanly():
    model = hpsim.load(QUARTER_CAR, t_end="200 s")  # about 15 s of wall time left alone
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="interrupted"):
        model.run()
    assert time.perf_counter() - start < 3.0
    # Nothing is left behind: the next run goes to its end.
    assert len(model.run(t_end="0.1 s")) == 101


STUDY = """\
study: short_table1
variants:
  - {{name: hydraulic, model: {models}/quarter_car/hydraulic.yaml}}
  - {{name: proposed, model: {models}/quarter_car/proposed_hpd.yaml}}
baseline: hydraulic
sweep: {{seed: [1, 2]}}
settings: {{t_end: 0.4 s}}
metrics:
  - {{name: sprung_acceleration, output: sprung_acc, statistic: rms}}
  - {{name: suspension_travel, output: susp_travel, statistic: rms}}
  - {{name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}}
"""


def test_a_study_summary_equals_hpsim_batch(tmp_path):
    study_file = tmp_path / "study.yaml"
    study_file.write_text(STUDY.format(models=SOURCE / "models"))
    study = hpsim.Study(study_file)
    assert study.name == "short_table1" and len(study.cases) == 4
    assert study.metrics == ["sprung_acceleration", "suspension_travel", "sprung_acceleration_wk"]
    states, lines = [], []
    summary = study.run(jobs=2, output=tmp_path / "python", progress=states.append,
                        messages=lines.append)
    run_cli("batch", study_file, "-j", "2", "-o", tmp_path / "cli")
    ours = (tmp_path / "python" / "summary.csv").read_bytes()
    assert ours == (tmp_path / "cli" / "summary.csv").read_bytes()
    assert (tmp_path / "python" / "summary.md").read_bytes() == (
        tmp_path / "cli" / "summary.md").read_bytes()
    pandas.testing.assert_frame_equal(summary, pandas.read_csv(tmp_path / "cli" / "summary.csv"))
    assert summary.attrs["failed"] == 0
    # The progress goes up to every case done, once at the end at least.
    assert states[-1]["done"] == states[-1]["total"] == 4 and states[-1]["failed"] == 0
    assert all(a["done"] <= b["done"] for a, b in zip(states, states[1:]))
    assert states[-1]["eta"] == 0 and states[-1]["elapsed"] > 0
    # Off a terminal, a line per case done comes to `messages` instead of stderr.
    assert len([line for line in lines if " done: " in line]) == 4, lines
    # Case by case, a study's case is a run of its model with its overrides.
    case = read_csv_columns(tmp_path / "python" / "cases" / "proposed__seed_2" / "result.csv")
    result = hpsim.load(QUARTER_CAR, set={"seed": 2}).run(t_end="0.4 s")
    assert numpy.array_equal(result["sprung_acc"], numpy.array(case["sprung_acc"]))


def test_a_bad_study_is_a_located_netlist_error(tmp_path):
    study_file = tmp_path / "bad.yaml"
    study_file.write_text(STUDY.format(models=SOURCE / "models").replace("statistic: rms}", "statistic: rsm}", 1))
    with pytest.raises(hpsim.NetlistError, match="unknown statistic 'rsm'") as caught:
        hpsim.Study(study_file)
    assert caught.value.file == str(study_file) and caught.value.line == 9


def test_help_explains_the_api():
    assert "GIL" in hpsim.Model.run.__doc__ and "t_end" in hpsim.Model.run.__doc__
    assert "set" in hpsim.load.__doc__ and "summary" in hpsim.Study.run.__doc__
    stub = pathlib.Path(hpsim.__file__).with_name("__init__.pyi").read_text()
    for name in hpsim.__all__:
        assert re.search(r"^(def|class) {}\b".format(name), stub, re.M), name


def test_keyboard_interrupt_stops_a_study_and_keeps_no_summary(tmp_path):
    study_file = tmp_path / "long.yaml"
    study_file.write_text(
        STUDY.format(models=SOURCE / "models").replace("t_end: 0.4 s", "t_end: 200 s"))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="resume=True"):
        hpsim.Study(study_file).run(jobs=2, output=tmp_path / "out")
    assert time.perf_counter() - start < 3.0
    assert not (tmp_path / "out" / "summary.csv").exists()
    # The request is forgotten: the next run goes to its end.
    assert len(hpsim.load(QUARTER_CAR).run(t_end="0.1 s")) == 101


def test_an_exception_in_a_progress_callback_stops_the_study(tmp_path):
    study_file = tmp_path / "study.yaml"
    study_file.write_text(STUDY.format(models=SOURCE / "models"))
    calls = []

    def fail(state):
        calls.append(state)
        raise ValueError("stop here")

    with pytest.raises(ValueError, match="stop here"):
        hpsim.Study(study_file).run(jobs=1, output=tmp_path / "out", progress=fail, quiet=True)
    assert len(calls) == 1 and not (tmp_path / "out" / "summary.csv").exists()
    assert len(hpsim.load(QUARTER_CAR).run(t_end="0.1 s")) == 101
