"""Benchmark of one mission: prints the timing breakdown, the warm re-solve an optimizer's
next iterate sees, and the adjoint gradient.

    python benchmarks/mission.py [CASE.toml ...]

For each case (default: cases/mission.toml, cases/baseline.toml, cases/integrated.toml):

* problem setup, seeding (thermal cases: the steady state of the mission start by
  pseudo-transient continuation; every later phase is seeded from the converged end of the
  one before it, inside the solve) and the first mission solve (cold start), each phase's
  Newton iterations, the line-search back-offs, the predictors given up and the wall of
  each phase;
* a warm re-solve after a 1 % change of all 18 HX design variables (``s`` of both sides and
  ``L`` of the six exchangers), from the converged mission;
* the adjoint (reverse-mode) total derivatives of the final fuel (and, for thermal cases, of
  the smooth mission maximum of the fuel feed temperature) with respect to the 18 variables.

Ratios are against the first solve of the same case in the same process. The whole-process
wall of ``t2t run CASE`` (reports included) is ``summary.json``'s ``timing_s``.

    python benchmarks/mission.py --profile CASE.toml

also profiles the first solve (cProfile: its overhead inflates the small calls) and prints
where the time goes: the exchangers, the engine, the Jacobian factorizations, the
linearizations and the line search's evaluations. The cost's growth with the grid is
``benchmarks/scaling.py``; the test run's wall time is ``benchmarks/test_suite.py``.
"""

import cProfile
import pstats
import sys
import time
import warnings
from pathlib import Path

warnings.filterwarnings("ignore")

import numpy as np  # noqa: E402

from t2t_mdao.config.data import cases_dir  # noqa: E402
from t2t_mdao.config.mission_case import load_mission_case  # noqa: E402
from t2t_mdao.mission.problem import build_mission_problem, initialize_mission  # noqa: E402
from t2t_mdao.mission.thermal import HX_IDS  # noqa: E402
from t2t_mdao.studies.run import FloatingPointCounter, mission_summary  # noqa: E402

#: The 18 HX design variables (pre-mission IVC outputs).
DESIGN = [f"pre_mission.design.hx{i}_{v}" for i in HX_IDS for v in ("s", "L")]


#: Profile table rows: label -> (file ending, function name), cumulative time.
PROFILE_ROWS = {
    "phase Newton solves": ("solvers.py", "solve"),
    "  transient exchangers: heat-transfer march": ("hx/transient.py", "_march"),
    "  turbofan cycle": ("turbofan/solve.py", "evaluate_turbofan"),
    "  sparse LU factorizations (splu)": ("linsolve.py", "splu"),
    "  linearizations (compute_partials)": ("explicitcomponent.py", "_compute_partials_wrapper"),
    "  line-search evaluations": ("solvers.py", "_iter_initialize"),
}


def profile_table(profiler, wall):
    """Cumulative seconds and shares of :data:`PROFILE_ROWS` in a profile."""
    stats = pstats.Stats(profiler).stats
    print(f"  profile of the first solve ({wall:.1f} s under cProfile):")
    for label, (fname, func) in PROFILE_ROWS.items():
        cum = sum(v[3] for (f, _, name), v in stats.items()
                  if f.endswith(fname) and name == func)
        print(f"    {label:46s} {cum:8.1f} s  {100 * cum / wall:5.1f} %")


def bench(path, profile=False):
    case = load_mission_case(path)
    t0 = time.perf_counter()
    prob = build_mission_problem(case)
    prob.setup(mode="rev")
    prob.final_setup()
    t_setup = time.perf_counter() - t0
    with FloatingPointCounter() as fp:
        t0 = time.perf_counter()
        initialize_mission(prob, case)
        t_seed = time.perf_counter() - t0
        profiler = cProfile.Profile() if profile else None
        t0 = time.perf_counter()
        if profiler:
            profiler.enable()
        prob.run_model()
        if profiler:
            profiler.disable()
        t_run1 = time.perf_counter() - t0
        n1 = prob.solve_log.summary()["newton_iterations"]
        first = list(prob.solve_log.records)
        mark = len(prob.solve_log.records)
        for name in DESIGN:
            prob.set_val(name, 1.01 * prob.get_val(name))
        t0 = time.perf_counter()
        prob.run_model()
        t_run2 = time.perf_counter() - t0
        n2 = prob.solve_log.summary(mark)["newton_iterations"]
    final = case.segments[-1].name
    of = [f"traj.{final}.timeseries.fuel_used_engine"]
    if prob.thermal is not None:
        of.append("limits.T_fuel_feed.max")
    t0 = time.perf_counter()
    J = prob.compute_totals(of=of, wrt=DESIGN, return_format="array")
    t_tot = time.perf_counter() - t0
    nodes = sum(prob.get_val(f"traj.{s.name}.timeseries.time").size for s in case.segments)
    print(f"case {case.name}: {len(case.segments)} phases, {nodes} timeseries nodes")
    print(f"  setup                              {t_setup:8.2f} s")
    print(f"  seeding (steady states)            {t_seed:8.2f} s")
    print(f"  first mission solve                {t_run1:8.2f} s   (1.00)   {n1} Newton "
          f"iterations")
    print("    " + ", ".join(f"{p} {n}/{s:.1f}s" for p, n, _, s, _ in first))
    if profiler:
        profile_table(profiler, t_run1)
    print(f"  warm re-solve, 18 HX vars +1 %     {t_run2:8.2f} s   ({t_run2 / t_run1:.2f})   "
          f"{n2} Newton iterations")
    print(f"  adjoint d({len(of)} outputs)/d(18 vars) {t_tot:8.2f} s   ({t_tot / t_run1:.2f}; "
          f"{t_tot / t_run2:.2f} of the re-solve), {J.size} entries, "
          f"finite: {bool(np.all(np.isfinite(J)))}")
    print(f"  line-search back-offs {prob.solve_log.backoffs}, predictors given up "
          f"{prob.solve_log.fallbacks}, NumPy floating-point warnings of trial points "
          f"{fp.count}")
    for name in DESIGN:  # the summary of the case as flown
        prob.set_val(name, prob.get_val(name) / 1.01)
    prob.run_model()
    s = mission_summary(prob, case, 0.0)
    print(f"  fuel {s['fuel_total_kg']:.2f} kg (engines {s['fuel_engine_kg']:.2f}, "
          f"IPP {s['fuel_ipp_kg']:.2f}); max thrust shortfall {s['thrust_shortfall_max_N']:.0f} N")
    if "max_K" in s:
        print("  max " + ", ".join(f"{k} {v:.2f} K" for k, v in s["max_K"].items())
              + f"; IPP speed {s['ipp_max_speed_rpm']:.0f} rpm")
    x = s["exergy_destroyed_GJ"]
    print("  exergy destroyed " + ", ".join(
        f"{k} {v:.2f} GJ ({100 * v / x['total']:.1f} %)" if k != "total" else f"{k} {v:.2f} GJ"
        for k, v in x.items()))


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--profile"]
    for p in args or [cases_dir() / f"{c}.toml" for c in ("mission", "baseline", "integrated")]:
        bench(Path(p), profile="--profile" in sys.argv)
