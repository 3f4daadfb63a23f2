"""Side-by-side tables of run folders, as ``t2t compare`` prints them: ``compare_runs``.

README, "Python API": the mission fuel, the exergy destroyed by subsystem and, per
exchanger, the design, mass and pressure drops of several runs (folders with a
``summary.json`` written by ``t2t run``, ``t2t optimize``, ``examples/run_mission.py`` or
``examples/run_baseline.py``). By default it compares ``reports/baseline`` and
``reports/mission`` of the repository: run ``examples/run_baseline.py`` and
``examples/run_mission.py`` first.

Run time: about a second (it reads JSON files).

Writes ``reports/comparison/`` (or ``--out DIR``): ``comparison.json`` (the returned table)
and ``comparison.html``.

Usage::

    python examples/compare_runs.py [RUN_DIR ...] [--out DIR]
"""

import argparse
from pathlib import Path

import t2t_mdao
from t2t_mdao.post.compare import format_comparison

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="*", type=Path,
                        default=[ROOT / "reports" / "baseline", ROOT / "reports" / "mission"],
                        help="run folders (default: the repository's reports/baseline and "
                             "reports/mission)")
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "comparison",
                        help="output folder (default: the repository's reports/comparison/)")
    args = parser.parse_args(argv)

    # side-by-side tables of run folders (`t2t compare`)
    table = t2t_mdao.compare_runs(args.runs, out=args.out)
    print(format_comparison(table))
    print(f"wrote {args.out / 'comparison.json'}")


if __name__ == "__main__":
    main()
