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

from t2t_mdao.config.casefile import check_number
from t2t_mdao.config.data import data_path, read_csv
from t2t_mdao.errors import UserInputError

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


#: Physical range of each column of a polar table, as keyword arguments of a range check.
#: ``CD``: a drag coefficient is positive, and no aircraft reaches 2 (a flat plate normal to
#: the flow, the bluffest shape, has C_D ~ 1.2-2; a complete aircraft's polar runs
#: 0.005-0.3): a larger value is a mistake of units (drag counts) or of column. ``mach``:
#: subsonic to hypersonic; ``CL``: beyond any wing with high-lift devices (|C_L| < 4).
POLAR_RANGES = {"mach": dict(lo=0.0, hi=5.0), "CL": dict(lo=-5.0, hi=5.0),
                "CD": dict(lo=0.0, hi=2.0, lo_open=True)}
#: Fewest grid values along each axis: the polar is interpolated with OpenMDAO's Akima
#: method (components/vehicle/air_vehicle.py), which needs four points per dimension.
POLAR_MIN_POINTS = 4


def read_polar_csv(path):
    """Read a long-form ``mach, CL, CD`` table into ``{'mach', 'cl', 'cd'}`` grid arrays.

    Every cell a finite number inside :data:`POLAR_RANGES`, the points a full rectangular
    grid of at least :data:`POLAR_MIN_POINTS` values per axis; anything else is a one-line
    :class:`~t2t_mdao.errors.UserInputError` naming the file, the row and the column.
    """
    points = {}
    for k, r in enumerate(read_csv(path, required=tuple(POLAR_RANGES)), start=1):
        m, c, d = (check_number(r[col], f"row {k} {col}", f"{path}: ", **rng)
                   for col, rng in POLAR_RANGES.items())
        if (m, c) in points:
            raise UserInputError(f"{path}: row {k} repeats the point mach = {m:g}, CL = {c:g}")
        points[m, c] = d
    mach = np.unique([m for m, _ in points])
    cl = np.unique([c for _, c in points])
    for col, grid in (("mach", mach), ("CL", cl)):
        if grid.size < POLAR_MIN_POINTS:
            raise UserInputError(f"{path}: column {col} has {grid.size} distinct values; "
                                 f"allowed: at least {POLAR_MIN_POINTS} (the interpolation "
                                 f"needs {POLAR_MIN_POINTS} per axis)")
    cd = np.full((mach.size, cl.size), np.nan)
    for (m, c), d in points.items():
        cd[np.searchsorted(mach, m), np.searchsorted(cl, c)] = d
    if np.isnan(cd).any():
        i, j = np.argwhere(np.isnan(cd))[0]
        raise UserInputError(f"{path}: the (mach, CL) points do not form a full grid: "
                             f"mach = {mach[i]:g}, CL = {cl[j]:g} is missing")
    return {"mach": mach, "cl": cl, "cd": cd}


def check_polar_covers(polar, mach_lo, mach_hi, path):
    """Raise a one-line :class:`~t2t_mdao.errors.UserInputError` unless the polar's Mach grid
    covers ``mach_lo``..``mach_hi`` (the aerodynamic Mach numbers the mission flies: the
    interpolation would extrapolate outside)."""
    lo, hi = float(polar["mach"][0]), float(polar["mach"][-1])
    if lo > mach_lo or hi < mach_hi:
        raise UserInputError(f"{path}: column mach covers {lo:g} to {hi:g}; the mission flies "
                             f"Mach {mach_lo:g} to {mach_hi:g}; allowed: a grid from at most "
                             f"{mach_lo:g} to at least {mach_hi:g}")


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else data_path("drag_polar.csv")
    write_polar_csv(out)
    print(f"wrote {out}")
