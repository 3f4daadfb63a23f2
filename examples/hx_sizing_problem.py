"""Size one heat exchanger with your own driver: :func:`t2t_mdao.build_hx_sizing_problem`.

The unconfigured ``om.Problem`` of one exchanger's minimum-mass sizing (README, "Python
API"): the shipped sizing case's design point of HX 1, its settings and bounds, solved with
OpenMDAO's SciPy SLSQP driver from the bounds' start point.

Run time: about 3 s on two cores.

Writes ``reports/hx_1_problem/hx_sizing_problem.json`` (or in ``--out DIR``): the mass and
pressure drops of the optimum. The problem itself writes nothing (no recorder).

Usage::

    python examples/hx_sizing_problem.py [--out DIR]
"""

import argparse
import json
from pathlib import Path

import openmdao.api as om

import t2t_mdao

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "hx_1_problem",
                        help="output folder (default: the repository's reports/hx_1_problem/)")
    args = parser.parse_args(argv)

    # an unconfigured problem for one exchanger: bring your own driver
    points, bounds, settings = t2t_mdao.load_sizing_case()      # shipped case and data
    prob = t2t_mdao.build_hx_sizing_problem(points["1"], settings, bounds)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=1e-9)
    prob.setup()
    prob.run_driver()
    m_hx = prob.get_val("m_hx", units="kg")
    dP = prob.get_val("dP", units="Pa")
    print(prob.get_val("m_hx", units="kg"), prob.get_val("dP", units="Pa"))
    print(f"m_hx_kg = {float(m_hx[0])}")
    print(f"dP_Pa = {float(dP[0])} {float(dP[1])}")

    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "hx_sizing_problem.json"
    path.write_text(json.dumps({"hx": "1", "m_hx_kg": float(m_hx[0]),
                                "dP_Pa": [float(v) for v in dP],
                                "success": bool(prob.driver.result.success)}, indent=2) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
