"""The complete tip-to-tail model over the mission: :func:`t2t_mdao.run_case` on a thermal case.

``cases/baseline.toml`` (README, "Python API"): the air vehicle, four turbofans, the
electrical and actuation loads, the APTMS and FTMS with their controllers and the six
exchangers in the original lumped model (docs/model.md §7.9): the fuel calibration case.

Run time: about 3-5 min on two cores (README: 170-220 s with nothing else
running; 290 s measured beside other jobs).

Writes ``reports/baseline/`` (or ``--out DIR``): ``summary.json`` (the returned dict),
``cases.sql``, ``n2.html``, the plots and ``report.html``.

Usage::

    python examples/run_baseline.py [--out DIR]
"""

import argparse
from pathlib import Path

import t2t_mdao

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "baseline",
                        help="output folder (default: the repository's reports/baseline/)")
    args = parser.parse_args(argv)

    # the complete T2T model (APTMS, FTMS, exchangers): the same call, a thermal case
    summary = t2t_mdao.run_case(CASES / "baseline.toml", out=args.out)
    print(summary["fuel_ipp_kg"], summary["max_K"])
    print(f"fuel_total_kg = {summary['fuel_total_kg']}")
    print(f"fuel_ipp_kg = {summary['fuel_ipp_kg']}")
    print(f"max_fuel_tank_K = {summary['max_K']['fuel_tank']}")
    print(f"wrote {args.out / 'summary.json'}")


if __name__ == "__main__":
    main()
