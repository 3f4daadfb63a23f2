"""One exchanger in a 600 s dymos phase: :func:`~t2t_mdao.studies.hx_transient.run_single_hx_study`.

HX 1 (README, "Python API") with the transient offset-strip-fin model on 10 axial nodes,
its inlets ramped smoothly from the design point; the collocation solution is re-integrated
with SciPy's BDF and the two compared. The exchanger's geometry is its global sizing.

Run time: about 50 s on two cores.

Writes ``reports/hx1_transient/`` (or ``--out DIR``): outlet-temperature, duty and
axial-profile plots (PNG) and ``hx_transient_study.json`` (the returned dict without
its time series).

Usage::

    python examples/single_hx_transient.py [--out DIR]
"""

import argparse
from pathlib import Path

from t2t_mdao.studies.hx_transient import run_single_hx_study

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "hx1_transient",
                        help="output folder (default: the repository's reports/hx1_transient/)")
    args = parser.parse_args(argv)

    # one exchanger in a 600 s dymos phase with smooth inlet ramps, re-integrated with BDF;
    # writes outlet-temperature, duty and axial-profile plots
    res = run_single_hx_study("1", model="transient_osf", n_axial=10, out=args.out)
    print(f"solve {res['solve_s']:.1f} s, BDF re-integration {res['simulate_s']:.1f} s")
    print(f"max_abs_diff_K = {res['max_abs_diff_K']}")
    print(f"min_Sgen_W_per_K = {res['min_Sgen_W_per_K']}")
    for plot in res["plots"]:
        print(f"wrote {plot}")


if __name__ == "__main__":
    main()
