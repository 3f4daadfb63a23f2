"""A run folder as data: :func:`t2t_mdao.load_run`, notebook style.

README, "Python API", "Results as data": the summary, the phases and any mission timeseries
of a folder written by ``t2t run`` or ``t2t optimize`` (or ``examples/run_mission.py``,
``examples/run_baseline.py``), in the units you ask for, and a table of a few of them. The
cells (``# %%``) run one after the other in an editor that knows them (VS Code, Spyder,
Jupytext) or as a script. By default it reads ``reports/mission`` of the repository: run
``examples/run_mission.py`` first.

Run time: about 2 s (it reads the folder's summary.json and cases.sql).

Writes ``reports/load_run/`` (or ``--out DIR``): ``timeseries.csv`` (mission time, phase,
altitude, Mach number, ambient temperature and engine fuel flow at every node) and
``altitude.png``. The run folder is only read.

Usage::

    python examples/load_run.py [RUN_DIR] [--out DIR]
"""

# %% the folder
import argparse
import csv
from pathlib import Path

import numpy as np

import t2t_mdao
from t2t_mdao.post.figures import pyplot

ROOT = Path(__file__).resolve().parents[1]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("run", nargs="?", type=Path, default=ROOT / "reports" / "mission",
                    help="run folder (default: the repository's reports/mission)")
parser.add_argument("--out", type=Path, default=ROOT / "reports" / "load_run",
                    help="output folder (default: the repository's reports/load_run/)")
args = parser.parse_args()

run = t2t_mdao.load_run(args.run)
print(run)

# %% the summary (summary.json) and, after `t2t optimize`, the optimization
print(f"case = {run.case_name}")
print(f"fuel_total_kg = {run.summary['fuel_total_kg']}")
print(f"exergy_destroyed_total_GJ = {run.summary['exergy_destroyed_GJ']['total']}")
print(f"optimized = {run.optimization is not None}")

# %% the phases in flight order, and what was recorded at every node
print(f"phases = {len(run.phases)}  ({', '.join(run.phases)})")
print(f"timeseries = {len(run.names())}")

# %% one timeseries over the whole mission: (time s, values, units), every phase in order;
# a phase boundary's node is there twice (once for each phase), at the same time
t, T_amb, units = run.timeseries("T_amb", units="degC")
print(f"T_amb_min_degC = {T_amb.min():.2f}")
print(f"mission_end_s = {t[-1]}")
top = run.peak("h", units="ft")
print(f"max_altitude_ft = {top.value:.1f}")
print(f"max_altitude_where = {top.phase} at {top.time:.0f} s")

# %% a name that was not recorded: a KeyError naming its close matches
try:
    run.timeseries("T_ambient")
except KeyError as exc:
    print(f"unknown name: {exc}")

# %% a table of a few series (numpy and csv here; run.to_dataframe() with pandas)
names = {"h": "m", "mach": None, "T_amb": "K", "W_fuel_engines": "kg/s"}
columns = {name: run.timeseries(name, units=u).values for name, u in names.items()}
args.out.mkdir(parents=True, exist_ok=True)
path = args.out / "timeseries.csv"
with path.open("w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["time_s", "phase"] + [f"{n}_{u.replace('/', '_per_')}" if u else n
                                      for n, u in names.items()])
    for k, (time, phase) in enumerate(zip(t, run.node_phases())):
        w.writerow([f"{time:.6g}", phase] + [f"{columns[n][k]:.9g}" for n in names])
print(f"rows = {len(t)}")
print(f"wrote {path}")
try:
    df = run.to_dataframe(list(names))
    print(df.head())
except ImportError as exc:  # pandas is not a dependency of t2t-mdao
    print(exc)

# %% a plot of your own: altitude with the phase boundaries
plt = pyplot()
fig, ax = plt.subplots(figsize=(8, 3))
t_ft, h_ft, _ = run.timeseries("h", units="ft")
ax.plot(t_ft, h_ft / 1e3)
for start in [t_ft[run.node_phases() == ph][0] for ph in run.phases[1:]]:
    ax.axvline(start, color="0.85", lw=0.6, zorder=0)
ax.set_xlabel("mission time, s")
ax.set_ylabel("altitude, kft")
ax.set_title(f"{run.case_name}: {np.ptp(t_ft):.0f} s, {len(run.phases)} phases")
fig.tight_layout()
fig.savefig(args.out / "altitude.png", dpi=100)
plt.close(fig)
print(f"wrote {args.out / 'altitude.png'}")
