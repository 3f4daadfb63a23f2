"""The original and the engineering sizing physics side by side (docs/model.md §7.11).

:func:`rate_original_design` takes a design sized with ``physics = "original"`` (its own
free-flow areas, as its recorder holds them) and rates its pressure drops with the
engineering physics: header to header, entrance and exit losses, a compressible gas core,
the core-outlet Mach number (or choking). :func:`compare_sizing_physics` sets that beside
the engineering optimum of the same exchanger. Used by ``examples/compare_hx_physics.py``
and the results page (docs/results.md §2.1).
"""

import json

import numpy as np

from t2t_mdao.components.hx.compressible import (
    DEFAULT_PRESSURE_SEGMENTS,
    gas_core_march,
    loss_coefficients,
)
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.studies.hx_sizing import build_hx_sizing_problem
from t2t_mdao.studies.hx_transient import _design_from_record

ORIGINAL_SIZES = cases_dir() / "data" / "hx_sizes_global.json"
ENGINEERING_SIZES = cases_dir() / "data" / "hx_sizes_global_engineering.json"
ENGINEERING_CASE = cases_dir() / "hx_sizing_engineering.toml"


def _evaluate(dp, record, settings, bounds):
    prob = build_hx_sizing_problem(dp, settings, bounds, name=f"hx_{dp.id}_physics_rating")
    prob.setup()
    for var, val in _design_from_record(record["design"], bounds).items():
        prob.set_val(var, val, units=bounds.units[var])
    prob.run_model()
    return prob


def rate_original_design(dp, record, settings, bounds):
    """Pressure drops of an original-physics design rated with the engineering physics.

    The design's free-flow areas, Reynolds numbers and friction factors are its own (the
    original sizing at that design); the gas sides are marched from the design-point
    pressure with the outlet temperatures of the design duty.

    Returns
    -------
    dict
        ``dP_Pa`` (2,) (the reported core drops), ``dP_rated_Pa`` (2,) (header to header;
        ``nan`` where choked), ``mach_out`` (2,) (0 for a liquid), ``choked`` (2,) bool.
    """
    prob = _evaluate(dp, record, settings, bounds)

    def get(name, units=None):
        return np.asarray(prob.get_val(name, units=units), dtype=float)

    A_c, D_h, sigma, Re, f, rho, cp = (get(n) for n in ("A_c", "D_h", "sigma", "Re", "f",
                                                        "rho", "cp"))
    L = get("L", "m")[0]
    G = dp.mdot / A_c
    phi = 4.0 * f * L / D_h
    Kc, Ke, _, _ = loss_coefficients(sigma, Re)
    T_out = dp.T_in + np.array([1.0, -1.0]) * dp.Q / (dp.mdot * cp)
    rated, mach, choked = np.zeros(2), np.zeros(2), np.zeros(2, dtype=bool)
    for i, fluid in enumerate(dp.fluids):
        if get_fluid(fluid).is_gas:
            one = np.ones(1)
            d, m, _, _, c = gas_core_march(dp.P[i] * one, dp.T_in[i] * one, T_out[i] * one,
                                           G[i] * one, phi[i] * one, Kc[i] * one, Ke[i] * one,
                                           sigma[i] * one, cp[i] * one,
                                           DEFAULT_PRESSURE_SEGMENTS)
            choked[i] = bool(c[0])
            rated[i], mach[i] = (np.nan, np.nan) if choked[i] else (d[0], m[0])
        else:
            rated[i] = G[i] ** 2 / (2.0 * rho[i]) * (Kc[i] + phi[i] + Ke[i])
    return {"dP_Pa": get("dP", "Pa"), "dP_rated_Pa": rated, "mach_out": mach, "choked": choked}


def compare_sizing_physics(original=ORIGINAL_SIZES, engineering=ENGINEERING_SIZES,
                           engineering_case=ENGINEERING_CASE):
    """One row per exchanger: the original optimum rated, beside the engineering optimum.

    Parameters
    ----------
    original, engineering : path-like
        ``hx_sizing.json`` files of the two physics (global method; the shipped ones by
        default).
    engineering_case : path-like
        The engineering sizing case (for its ``mach_max``).

    Returns
    -------
    list of dict
        ``id``, ``name``, ``original`` (``mass_kg`` and :func:`rate_original_design`'s
        figures) and ``engineering`` (``mass_kg``, ``dP_Pa``, ``mach_out``, ``core``,
        ``outside_range``).
    """
    points, bounds, settings = load_sizing_case()
    _, _, eng_settings = load_sizing_case(engineering_case)
    orig = json.loads(open(original).read())
    eng = json.loads(open(engineering).read())
    rows = []
    for hx_id, dp in points.items():
        o, e = orig[hx_id]["global"], eng[hx_id]["global"]
        rating = rate_original_design(dp, o, settings, bounds)
        outside = [f"{side} {name}" for side, flags in e.get("correlation_range", {}).items()
                   for name, flag in flags.items() if not flag["inside"]]
        rows.append({
            "id": hx_id, "name": dp.name,
            "original": dict(rating, mass_kg=o["mass_kg"]),
            "engineering": {"mass_kg": e["mass_kg"],
                            "dP_Pa": np.array([e["dP_cold_Pa"], e["dP_hot_Pa"]]),
                            "mach_out": np.array([e.get("mach_out_cold", 0.0),
                                                  e.get("mach_out_hot", 0.0)]),
                            "mach_max": eng_settings.mach_max,
                            "core": e.get("core"), "outside_range": outside},
        })
    return rows
