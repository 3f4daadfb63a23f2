"""One mission, as ``t2t run cases/mission.toml`` flies it: :func:`t2t_mdao.run_case`.

The 12-segment, 7,700 s mission of the air vehicle on four turbofans, loaded by the
electrical and actuation duty cycles, without the thermal-management subsystems (README,
"Python API").

Run time: about 25-30 s (setup, solve and the reports) on two cores.

Writes ``reports/mission/`` (or ``--out DIR``): ``summary.json`` (the returned dict),
``cases.sql``, ``n2.html``, the plots and ``report.html``.

Usage::

    python examples/run_mission.py [--out DIR]
"""

import argparse
from pathlib import Path

import t2t_mdao

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "mission",
                        help="output folder (default: the repository's reports/mission/)")
    args = parser.parse_args(argv)

    # one mission, as `t2t run` does it; returns the content of summary.json
    summary = t2t_mdao.run_case(CASES / "mission.toml", out=args.out)
    print(summary["fuel_engine_kg"])
    print(f"fuel_engine_kg = {summary['fuel_engine_kg']}")
    print(f"fuel_total_kg = {summary['fuel_total_kg']}")
    print(f"wrote {args.out / 'summary.json'}")


if __name__ == "__main__":
    main()
