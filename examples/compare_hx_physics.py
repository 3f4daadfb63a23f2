"""The original and the engineering sizing physics side by side, per exchanger.

The six shipped global optima of the original physics (``cases/data/hx_sizes_global.json``,
``cases/hx_sizing.toml``) rated with the engineering physics (docs/model.md §7.11): header
to header, with entrance and exit losses and a compressible gas core, from their own
free-flow areas. Beside them the engineering optima
(``cases/data/hx_sizes_global_engineering.json``, ``cases/hx_sizing_engineering.toml``):
mass, drops, outlet Mach number, the block's dimensions and what lies outside the
Manglik-Bergles data range. :func:`t2t_mdao.studies.hx_physics.compare_sizing_physics` does the
work; nothing is re-sized.

Run time: about 5 s on two cores.

Writes ``reports/hx_physics/hx_physics.json`` (or ``--out DIR``): the rows of the table.

Usage::

    python examples/compare_hx_physics.py [--out DIR]
"""

import argparse
import json
from pathlib import Path

import numpy as np

from t2t_mdao.studies.hx_physics import compare_sizing_physics

ROOT = Path(__file__).resolve().parents[1]


def _kpa(values):
    return " / ".join("choked" if np.isnan(v) else f"{v / 1e3:.1f}" for v in values)


def _mach(values):
    return " / ".join("-" if v == 0.0 else ("choked" if np.isnan(v) else f"{v:.2f}")
                      for v in values)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "reports" / "hx_physics",
                        help="output folder (default: the repository's reports/hx_physics/)")
    args = parser.parse_args(argv)
    rows = compare_sizing_physics()
    print(f"{'HX':>2}  {'original kg':>11}  {'dP reported kPa':>15}  {'dP rated kPa':>15}  "
          f"{'Mach':>11}  {'engineering kg':>14}  {'dP kPa':>11}  {'Mach':>9}  core W x H x L mm")
    for r in rows:
        o, e = r["original"], r["engineering"]
        c = e["core"]
        print(f"{r['id']:>2}  {o['mass_kg']:>11.2f}  {_kpa(o['dP_Pa']):>15}  "
              f"{_kpa(o['dP_rated_Pa']):>15}  {_mach(o['mach_out']):>11}  "
              f"{e['mass_kg']:>14.2f}  {_kpa(e['dP_Pa']):>11}  {_mach(e['mach_out']):>9}  "
              f"{1e3 * c['width_m']:.0f} x {1e3 * c['height_m']:.0f} x {1e3 * c['length_m']:.0f}")
    choked = [r["id"] for r in rows if np.any(r["original"]["choked"])]
    print(f"original optima whose gas flow chokes: {', '.join(choked) or 'none'}")
    print(f"original_choked = {len(choked)}")
    print(f"original_mass_kg = {sum(r['original']['mass_kg'] for r in rows)}")
    print(f"engineering_mass_kg = {sum(r['engineering']['mass_kg'] for r in rows)}")
    mach_max = max(float(np.max(r["engineering"]["mach_out"])) for r in rows)
    print(f"engineering_mach_max = {mach_max}")
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "hx_physics.json"
    # NaN (a choked side's drop) is written as null
    path.write_text(json.dumps(rows, indent=1, default=lambda a: [
        None if np.isnan(v) else v for v in np.asarray(a, dtype=float).tolist()]))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
