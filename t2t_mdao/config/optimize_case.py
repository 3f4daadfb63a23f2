"""The ``[optimize]`` section of a mission case: its schema, objectives and default bounds.

Read by ``t2t optimize`` (:func:`t2t_mdao.studies.optimize.optimize_settings`, which adds the
checks that need the case: bounds in order, a thermal case); here so that the configuration
layer, which documents every case field (``docs/case-reference.md``), knows them.
"""

from t2t_mdao.components.hx.geometry import DESIGN_RANGES
from t2t_mdao.config.casefile import Field
from t2t_mdao.config.data import DP_MAX_PA
from t2t_mdao.config.sizing_case import CORRELATION_RANGE_MODES

OBJECTIVES = ("fuel", "exergy")
#: Default bounds of each objective (docs/model.md §10.2): fin channel width s (mm), core
#: length L (m).
DEFAULT_BOUNDS = {"fuel": {"s": (0.83, 2.08), "L": (0.05, 2.5)},
                  "exergy": {"s": (0.83, 1.0), "L": (0.05, 1.5)}}

#: Case-file schema of the ``[optimize]`` section.
OPTIMIZE_SCHEMA = {
    "objective": Field(str, "fuel", choices=OBJECTIVES, doc="what to minimize"),
    "start": Field(str, "individual", choices=("individual", "center"),
                   doc="start point: the individually optimized exchangers (hx.sizes; re-sized "
                       "inside the bounds where they lie outside) or every s at the centre of "
                       "its bounds with the longest L at 90 % of the pressure-drop limit"),
    "optimizer": Field(str, "auto", choices=("auto", "SLSQP", "IPOPT", "SNOPT"),
                       doc="auto: SNOPT or IPOPT when pyOptSparse has them, else SciPy SLSQP "
                           "(with back-off); IPOPT: pyOptSparse's, else cyipopt's (pip "
                           "install \"t2t-mdao[ipopt]\"); SNOPT needs pyOptSparse"),
    "maxiter": Field(int, 50, lo=1, hi=1000, doc="optimizer iterations"),
    "tol": Field(float, 1e-6, lo=1e-12, hi=1e-2,
                 doc="optimizer tolerance on the scaled objective (1e4 kg of fuel, 500 GJ)"),
    "s_bounds_mm": Field(list, [], item=float, lo=DESIGN_RANGES["s"][0], hi=DESIGN_RANGES["s"][1],
                         doc="[lower, upper] of every s, mm; [] = the objective's default"),
    "L_bounds_m": Field(list, [], item=float, lo=DESIGN_RANGES["L"][0], hi=DESIGN_RANGES["L"][1],
                        doc="[lower, upper] of every L, m; [] = the objective's default"),
    "dP_min_Pa": Field(float, 1.0, lo=0.0, hi=DP_MAX_PA,
                       doc="lower bound of every pressure drop, Pa"),
    "dP_max_Pa": Field(float, 3.0e4, lo=1.0, hi=DP_MAX_PA,
                       doc="upper bound of every pressure drop, Pa"),
    "max_failures": Field(int, 10, lo=0, hi=1000,
                          doc="failed model evaluations the optimizer backs off from before it "
                              "stops"),
    "penalty": Field(float, 0.1, lo=1e-6, hi=1e6, lo_open=False,
                     doc="relative objective penalty of a failed evaluation (back-off)"),
    "correlation_range": Field(str, "report", choices=CORRELATION_RANGE_MODES,
                               doc="report whether each exchanger's alpha, delta, gamma and "
                                   "design-point Re lie in the Manglik-Bergles data, or also "
                                   "constrain them there (docs/model.md §7.11)"),
}
