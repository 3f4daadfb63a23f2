"""Generic flying-wing drag polar: the ``C_D(Mach, C_L)`` table shipped in ``cases/data``.

The original T2T model used a ``C_L -> C_D`` lookup table; this module generates a generic
one from a parabolic polar plus a transonic drag rise and writes it as data:

    C_D = C_D0 + K C_L^2 + dC_D,wave(Mach, C_L)

* ``K = 1 / (pi AR e)`` with aspect ratio 5.74 (52.4 m span over 478 m^2, B-2-like) and
  Oswald factor 0.85.
* Wave drag from Korn's drag-divergence Mach number ``M_dd = kappa/cos(L) - (t/c)/cos^2(L)
  - C_L/(10 cos^3(L))`` (kappa = 0.95 supercritical section, sweep L = 33 deg, t/c = 0.17
  for a thick flying-wing centre body), ``M_crit = M_dd - (0.1/80)^(1/3)`` and Lock's fourth
  power law ``dC_D = 20 (M - M_crit)^4`` above ``M_crit`` (Mason, *Configuration
  Aerodynamics*, ch. 7).
* ``C_D0`` is the calibration knob of the mission fuel (docs/model.md §4): 0.0072 (a clean
  flying wing; published B-2 estimates are 0.006-0.008) puts the baseline case
  (``cases/baseline.toml``: original lumped exchangers, every thermal system flown) at the
  original model's total fuel, 11,036 kg.

Regenerate the CSV with ``python -m t2t_mdao.config.drag_polar [path]``.
"""

import csv
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MACH_GRID = np.array([0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85,
                      0.9, 0.95])
CL_GRID = np.round(np.arange(-0.2, 1.41, 0.1), 10)


@dataclass
class PolarParameters:
    """Parameters of the generic polar (see the module docstring)."""

    CD0: float = 0.0072
    aspect_ratio: float = 5.74
    oswald: float = 0.85
    kappa: float = 0.95
    sweep_deg: float = 33.0
    thickness: float = 0.17

    @property
    def K(self):
        return 1.0 / (np.pi * self.aspect_ratio * self.oswald)


def generic_polar(mach, cl, params=None):
    """``C_D`` on the grid ``mach x cl`` (2-D array, Mach along axis 0)."""
    p = params or PolarParameters()
    M, CL = np.meshgrid(np.asarray(mach, float), np.asarray(cl, float), indexing="ij")
    cos = np.cos(np.radians(p.sweep_deg))
    m_dd = p.kappa / cos - p.thickness / cos**2 - np.abs(CL) / (10.0 * cos**3)
    m_crit = m_dd - (0.1 / 80.0) ** (1.0 / 3.0)
    wave = 20.0 * np.clip(M - m_crit, 0.0, None) ** 4
    return p.CD0 + p.K * CL**2 + wave


def write_polar_csv(path, params=None):
    """Write the table in long form: columns mach, CL, CD."""
    cd = generic_polar(MACH_GRID, CL_GRID, params)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["mach", "CL", "CD"])
        for i, m in enumerate(MACH_GRID):
            for j, c in enumerate(CL_GRID):
                w.writerow([f"{m:.4f}", f"{c:.4f}", f"{cd[i, j]:.8f}"])


def read_polar_csv(path):
    """Read a long-form ``mach, CL, CD`` table into ``{'mach', 'cl', 'cd'}`` grid arrays.

    Raises ValueError if the points do not form a full rectangular grid.
    """
    with open(path, newline="") as fh:
        rows = [(float(r["mach"]), float(r["CL"]), float(r["CD"])) for r in csv.DictReader(fh)]
    mach = np.unique([r[0] for r in rows])
    cl = np.unique([r[1] for r in rows])
    if len(rows) != mach.size * cl.size:
        raise ValueError(f"{path}: the (mach, CL) points do not form a full grid")
    cd = np.full((mach.size, cl.size), np.nan)
    for m, c, d in rows:
        cd[np.searchsorted(mach, m), np.searchsorted(cl, c)] = d
    if np.isnan(cd).any():
        raise ValueError(f"{path}: the (mach, CL) points do not form a full grid")
    return {"mach": mach, "cl": cl, "cd": cd}


if __name__ == "__main__":
    from t2t_mdao.config.data import data_path

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else data_path("drag_polar.csv")
    write_polar_csv(out)
    print(f"wrote {out}")
