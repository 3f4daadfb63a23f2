"""Size one heat exchanger for minimum mass with :func:`t2t_mdao.size_hx`.

The study behind ``t2t size-hx --hx 5 --method global --fin-efficiency fixed`` (README,
"Python API"): the global method (a Latin-hypercube sample of the 11 design variables, then
gradient searches from the best samples) on HX 5 of the shipped sizing case
(``cases/hx_sizing.toml``), with the fixed overall surface efficiency of the case.

Run time: about 10 s on two cores.

Writes ``reports/hx_5/`` (or ``--out DIR``): ``hx_sizing.json`` (the returned dict),
``hx_sizing_fixed.json``, the recorder and N2 diagram of each search and ``report.html``.

Usage::

    python examples/size_one_exchanger.py [--out DIR]
"""

import argparse
from pathlib import Path

import t2t_mdao

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "hx_5",
                        help="output folder (default: the repository's reports/hx_5/)")
    args = parser.parse_args(argv)

    # the study behind `t2t size-hx`; returns the content of hx_sizing.json
    results = t2t_mdao.size_hx(hx="5", method="global", fin_efficiency="fixed", out=args.out)
    best = results["5"]["global"]
    print(f"HX 5 ({results['5']['name']}): mass {best['mass_kg']:.4f} kg")
    print(f"mass_kg = {best['mass_kg']}")
    print(f"wrote {args.out / 'hx_sizing.json'}")


if __name__ == "__main__":
    main()
