"""The mission-integrated optimization, as ``t2t optimize`` runs it: :func:`t2t_mdao.optimize_case`.

``cases/optimize_fuel.toml`` (README, "Python API"): the 18 design variables (``s_cold``,
``s_hot`` and ``L`` of the six exchangers) minimizing the mission fuel (engines + IPP) over
the transient thermal mission, subject to the pressure-drop bounds of every exchanger and the
mission limits, from the individually optimized exchangers. ``--maxiter N`` overrides the
case's iteration limit (50) for a short run.

Run time: tens of minutes on two cores (README: 31 min to the optimum, 9 iterations);
with ``--maxiter 1`` roughly 10 min (an estimate from the README's timings: set-up about
1 min, the start-point solve 5 min, then one gradient and the line search's missions).

Writes ``reports/optimize_fuel/`` (or ``--out DIR``): ``optimization.json`` (the returned
dict), ``summary.json`` of the mission at the optimum, ``cases.sql``, ``driver_cases.sql``,
the plots and ``report.html``.

Usage::

    python examples/optimize_fuel.py [--out DIR] [--maxiter N]
"""

import argparse
from pathlib import Path

import t2t_mdao

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "optimize_fuel",
                        help="output folder (default: the repository's reports/optimize_fuel/)")
    parser.add_argument("--maxiter", type=int, default=None,
                        help="optimizer iterations (default: the case's, 50)")
    args = parser.parse_args(argv)

    # the mission-integrated optimization, as `t2t optimize` does it (tens of minutes);
    # returns the content of optimization.json
    res = t2t_mdao.optimize_case(CASES / "optimize_fuel.toml", out=args.out,
                                 maxiter=args.maxiter)
    print(res["initial"], res["final"], res["design"]["1"])
    print(f"initial_kg = {res['initial']}")
    print(f"final_kg = {res['final']}")
    print(f"iterations = {res['iterations']}, success = {res['success']} ({res['message']})")
    print(f"wrote {args.out / 'optimization.json'}")


if __name__ == "__main__":
    main()
