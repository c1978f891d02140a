# %% [markdown]
# # Accumulator precharge of the proposed damper, swept from Python
#
# The quarter car of the paper (Eqs. 18-19) with the proposed hydro-pneumatic damper,
# on its random-step road: how do ride comfort (RMS sprung acceleration) and suspension
# travel change with the accumulators' gas precharge? Eight runs, in parallel threads
# (hpsim releases the GIL while it integrates).
#
# Run it as a script (`python3 examples/python/precharge_sweep.py [FIGURE.png]`) or cell
# by cell in an editor that knows `# %%` cells. HPSIM_EXAMPLE_T_END shortens the runs.

# %%
import os
import pathlib
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy

import hpsim

here = pathlib.Path(__file__).resolve().parent
model = hpsim.load(here.parent.parent / "models" / "quarter_car" / "proposed_hpd.yaml")
t_end = os.environ.get("HPSIM_EXAMPLE_T_END", "{:g} s".format(model.settings["t_end"]))
precharge = model.parameters["damper.precharge"]
print("{}: {} = {:.3g} MPa ({}), runs of {}".format(
    model.name, precharge.name, precharge.value / 1e6, precharge.description, t_end))

# %% The sweep: 8 precharges below the accumulators' 7 MPa working pressure.
precharges = numpy.linspace(3.5e6, 6.3e6, 8)  # Pa


def run(value):
    result = model.run(t_end=t_end, set={"damper.precharge": "{!r} Pa".format(float(value))})
    return result.metrics(["rms:sprung_acc", "rms:susp_travel"])


with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
    metrics = list(pool.map(run, precharges))
acceleration = numpy.array([m["rms:sprung_acc"] for m in metrics])
travel = numpy.array([m["rms:susp_travel"] for m in metrics])
for value, a, z in zip(precharges, acceleration, travel):
    print("precharge {:.2f} MPa: RMS sprung acceleration {:.4f} m/s^2, RMS travel {:.2f} mm".format(
        value / 1e6, a, z * 1e3))

# %% The figure.
figure, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 5.5))
top.plot(precharges / 1e6, acceleration, "o-")
top.set_ylabel("RMS sprung acceleration [m/s²]")
top.set_title("Quarter car, proposed HPD: accumulator precharge ({})".format(t_end))
bottom.plot(precharges / 1e6, travel * 1e3, "s-", color="tab:orange")
bottom.set_ylabel("RMS suspension travel [mm]")
bottom.set_xlabel("precharge [MPa]")
for axis in (top, bottom):
    axis.grid(alpha=0.3)
figure.tight_layout()
output = sys.argv[1] if len(sys.argv) > 1 else "python_precharge_sweep.png"
figure.savefig(output, dpi=110)
print("->", output)
