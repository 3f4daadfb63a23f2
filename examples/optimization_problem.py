"""The optimization problem with your own driver: :func:`t2t_mdao.build_optimization_problem`.

``cases/optimize_exergy.toml`` (README, "Python API"): the mission problem with the 18
design variables, the pressure-drop and mission-limit constraints and the exergy objective
of the case's ``[optimize]`` section, driven by OpenMDAO's plain SciPy SLSQP driver (no
back-off from failed mission evaluations, unlike ``t2t optimize``) with adjoint derivatives.
The start is that of ``t2t optimize``: the case's exchanger sizes (``hx.sizes``), those
outside the bounds re-sized inside them
(:func:`~t2t_mdao.studies.optimize.individual_start`).

Run time: tens of minutes on two cores with the default ``--maxiter 5``; with
``--maxiter 1`` roughly 10 min (an estimate from the README's timings of ``t2t optimize``:
set-up about 1 min, the start-point solve 5 min, then a gradient and a mission or two).

Writes ``reports/optimization_problem/optimization_problem.json`` (or in ``--out DIR``): the
objective, the driver's verdict and the final design. The problem itself writes nothing
(no recorder).

Usage::

    python examples/optimization_problem.py [--out DIR] [--maxiter N]
"""

import argparse
import json
from pathlib import Path

import openmdao.api as om

import t2t_mdao
from t2t_mdao.config.mission_case import load_mission_case
from t2t_mdao.mission.problem import initialize_mission
from t2t_mdao.studies.optimize import design_values, individual_start, optimize_settings

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "optimization_problem",
                        help="output folder (default: the repository's "
                             "reports/optimization_problem/)")
    parser.add_argument("--maxiter", type=int, default=5, help="SLSQP iterations (default 5)")
    args = parser.parse_args(argv)

    # the optimization problem (design variables, constraints, objective) with your driver
    case = load_mission_case(CASES / "optimize_exergy.toml")
    prob = t2t_mdao.build_optimization_problem(case)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=args.maxiter)
    prob.setup(mode="rev")
    # the start `t2t optimize` takes: the exchangers whose sizes lie outside the case's bounds
    # (HX 2, 3 and 6 here) re-sized inside them; clipped to the bounds by the driver instead,
    # their pressure drops would start at up to ~10 times the limit
    start, resized = individual_start(case, optimize_settings(case))
    for i, d in start.items():
        prob.set_val(f"pre_mission.design.hx{i}_s", d["s"], units="mm")
        prob.set_val(f"pre_mission.design.hx{i}_L", d["L"], units="m")
    print(f"re-sized inside the bounds: HX {', '.join(resized)}")
    initialize_mission(prob, case)
    prob.run_driver()

    exergy = float(prob.get_val("exergy.X_des_total", units="GJ")[0])
    result = prob.driver.result
    print(f"X_des_total_GJ = {exergy}")
    print(f"success = {result.success}, iterations = {result.iter_count}")
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "optimization_problem.json"
    path.write_text(json.dumps({"case": case.name, "X_des_total_GJ": exergy,
                                "success": bool(result.success),
                                "iterations": int(result.iter_count),
                                "design": design_values(prob)}, indent=2) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
