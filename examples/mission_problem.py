"""The mission as an unconfigured problem: :func:`t2t_mdao.build_mission_problem`.

``cases/mission.toml`` (README, "Python API") built as an ``om.Problem`` without a driver,
set up, seeded by :func:`~t2t_mdao.mission.problem.initialize_mission` and solved once with
``run_model``. Add your own design variables (the exchangers' are
``pre_mission.design.hx<id>_s`` and ``pre_mission.design.hx<id>_L``), constraints and driver
before ``setup``.

Run time: about 20-25 s on two cores.

Writes ``reports/mission_problem/mission_problem.json`` (or in ``--out DIR``): the engine
fuel and the total exergy destroyed. The problem itself writes nothing (no recorder).

Usage::

    python examples/mission_problem.py [--out DIR]
"""

import argparse
import json
from pathlib import Path

import t2t_mdao
from t2t_mdao.mission.problem import initialize_mission

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "mission_problem",
                        help="output folder (default: the repository's reports/mission_problem/)")
    args = parser.parse_args(argv)

    # the mission as an unconfigured problem (HX design variables: pre_mission.design.hx<id>_s,
    # _L; thermal cases add smooth mission maxima limits.<T_fuel_feed|T_tank|...>.max)
    prob = t2t_mdao.build_mission_problem(CASES / "mission.toml")
    prob.setup()
    initialize_mission(prob)
    prob.run_model()
    fuel = prob.get_val("traj.seg12.timeseries.fuel_used_engine")[-1]
    exergy = prob.get_val("exergy.X_des_total", units="GJ")
    print(fuel)
    print(exergy)
    print(f"fuel_engine_kg = {float(fuel[0])}")
    print(f"X_des_total_GJ = {float(exergy[0])}")

    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "mission_problem.json"
    path.write_text(json.dumps({"case": prob.case.name, "fuel_engine_kg": float(fuel[0]),
                                "X_des_total_GJ": float(exergy[0])}, indent=2) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
