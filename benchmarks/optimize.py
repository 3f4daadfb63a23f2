"""Benchmark of the mission-integrated optimization: prints wall time, iterations, model
and gradient evaluations for both objectives.

    python benchmarks/optimize.py [--out DIR] [CASE.toml ...]

Default cases: cases/optimize_fuel.toml and cases/optimize_exergy.toml (their ``[optimize]``
settings, start at the individually optimized exchangers). Beside each: the original's
Simulink optimization (docs/model.md §10.2): 863 mission simulations in 12 days for the fuel
problem, 422 in 3 days for the exergy problem; printed as the original's time over this run's wall
time. Model and gradient times are also given as ratios to the first (cold) mission solve
at the start point, measured in the same run, and each evaluation's and gradient's wall time
(optimization.json's ``evaluations`` and ``gradients``).
"""

import argparse
import json
import time
import warnings
from pathlib import Path

warnings.filterwarnings("ignore")

from t2t_mdao.config.data import cases_dir  # noqa: E402
from t2t_mdao.studies.optimize import optimize_case  # noqa: E402

#: The original model's optimizations (docs/model.md §10.2): simulations, days.
ORIGINAL = {"fuel": (863, 12.0), "exergy": (422, 3.0)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="*", help="optimization case files")
    parser.add_argument("--out", default="reports/benchmarks", help="output folder root")
    args = parser.parse_args()
    paths = args.cases or [cases_dir() / f"optimize_{o}.toml" for o in ("fuel", "exergy")]
    for path in paths:
        path = Path(path)
        t0 = time.perf_counter()
        res = optimize_case(path, out=Path(args.out) / path.stem)
        wall = time.perf_counter() - t0
        sims, days = ORIGINAL[res["objective"]]
        print(f"{path.name}: {res['objective']} {res['initial']:.6g} -> {res['final']:.6g} "
              f"{res['objective_units']} ({res['improvement_percent']:.3f} %), "
              f"success {res['success']}, max violation {res['max_constraint_violation']:.1e}")
        print(f"  wall {wall:8.1f} s; {res['iterations']} iterations, "
              f"{res['model_evaluations']} model evaluations, "
              f"{res['gradient_evaluations']} gradient evaluations "
              f"({res['failed_evaluations']} failed)")
        t1 = res["start_solve_s"]
        print(f"  start-point mission solve {t1:.1f} s (1.00); model evaluations "
              f"{res['model_time_s']:.1f} s ({res['model_time_s'] / t1:.2f}), gradients "
              f"{res['gradient_time_s']:.1f} s ({res['gradient_time_s'] / t1:.2f})")
        print("  per evaluation, s (Newton iterations): " + ", ".join(
            f"{e['seconds']:.1f} ({e['newton_iterations']})" for e in res["evaluations"]))
        print("  per gradient, s: " + ", ".join(f"{g['seconds']:.1f}" for g in res["gradients"]))
        print("  timing_s: " + json.dumps(res["timing_s"]))
        print(f"  original (Simulink): {sims} simulations, {days:g} days = "
              f"{days * 86400 / wall:.0f} x this wall time")
        print("  " + json.dumps(res["design"]))


if __name__ == "__main__":
    main()
