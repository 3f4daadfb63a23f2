"""Benchmark of one mission: prints setup, run, and total-derivative wall times.

    python benchmarks/mission.py [CASE.toml ...]

For each case (default: cases/mission.toml, cases/baseline.toml, cases/integrated.toml):
problem setup (for thermal cases including the steady states that seed every phase), the
first mission run (cold start of every Newton solve), a second run from the converged state
(what an optimizer's line search sees), one total derivative of the final fuel (and, for
thermal cases, of the maximum fuel temperature) with respect to the 18 HX design variables
(s_cold, s_hot, L of six exchangers), the node and state counts. Ratios are against the
first run of the same case in the same process.
"""

import sys
import time
import warnings
from pathlib import Path

warnings.filterwarnings("ignore")

from t2t_mdao.data import cases_dir  # noqa: E402
from t2t_mdao.mission_case import load_mission_case  # noqa: E402
from t2t_mdao.problems import build_mission_problem, initialize_mission  # noqa: E402
from t2t_mdao.run import mission_summary  # noqa: E402


def bench(path):
    case = load_mission_case(path)
    t0 = time.perf_counter()
    prob = build_mission_problem(case)
    prob.setup()
    initialize_mission(prob, case)
    prob.final_setup()
    t_setup = time.perf_counter() - t0
    t0 = time.perf_counter()
    prob.run_model()
    t_run1 = time.perf_counter() - t0
    t0 = time.perf_counter()
    prob.run_model()
    t_run2 = time.perf_counter() - t0
    final = case.segments[-1].name
    of = [f"traj.{final}.timeseries.fuel_used_engine"]
    if prob.thermal is not None:
        of.append("limits.T_fuel_feed.max")
    wrt = [f"pre_mission.design.hx{i}_{v}" for i in range(1, 7) for v in ("s", "L")]
    t0 = time.perf_counter()
    J = prob.compute_totals(of=of, wrt=wrt, return_format="array")
    t_tot = time.perf_counter() - t0
    nodes = sum(prob.get_val(f"traj.{s.name}.timeseries.time").size for s in case.segments)
    n_states = sum(prob.get_val(f"traj.{s.name}.timeseries.{n}").shape[1]
                   for s in case.segments[:1] for n in getattr(prob.model.traj.phases, final).state_options)
    print(f"case {case.name}: {len(case.segments)} phases, {nodes} timeseries nodes, "
          f"{n_states} state values per node")
    print(f"  setup                        {t_setup:8.2f} s")
    print(f"  first mission run            {t_run1:8.2f} s   (1.00)")
    print(f"  second run (warm)            {t_run2:8.2f} s   ({t_run2 / t_run1:.2f})")
    print(f"  d({len(of)} outputs)/d(18 HX vars) {t_tot:7.2f} s   ({t_tot / t_run1:.2f}), "
          f"{J.size} entries")
    s = mission_summary(prob, case, t_setup + t_run1)
    print(f"  fuel {s['fuel_total_kg']:.1f} kg (engines {s['fuel_engine_kg']:.1f}, "
          f"IPP {s['fuel_ipp_kg']:.1f}); max thrust shortfall {s['thrust_shortfall_max_N']:.0f} N")
    if "max_K" in s:
        print("  max " + ", ".join(f"{k} {v:.1f} K" for k, v in s["max_K"].items())
              + f"; IPP speed {s['ipp_max_speed_rpm']:.0f} rpm")
    x = s["exergy_destroyed_GJ"]
    print("  exergy destroyed " + ", ".join(
        f"{k} {v:.2f} GJ ({100 * v / x['total']:.1f} %)" if k != "total" else f"{k} {v:.2f} GJ"
        for k, v in x.items()))


if __name__ == "__main__":
    for p in sys.argv[1:] or [cases_dir() / f"{c}.toml" for c in ("mission", "baseline",
                                                                  "integrated")]:
        bench(Path(p))
