"""Pre-mission group: the six heat exchangers sized at their design points.

The mission design vector of docs/model.md §10.2 lives here: ``s_cold``, ``s_hot`` (mm) and
``L`` (m) of each exchanger, 18 values, as outputs of the ``design`` IndepVarComp
(``hx<id>_s`` of shape 2 and ``hx<id>_L``). The other fin dimensions are held at the
exchanger's per-HX optimum (read from an ``hx_sizing.json`` produced by ``t2t size-hx``).
Each exchanger is an :class:`~t2t_mdao.components.hx.sizing.HXSizing` at its design point;
its mass, pressure drops and geometry feed the mission as static trajectory parameters.
"""

import openmdao.api as om

from t2t_mdao.components.hx.geometry import FIN_DIMENSIONS
from t2t_mdao.components.hx.sizing import HXSizing
from t2t_mdao.config.data import read_hx_sizes as read_checked_hx_sizes

#: Mission design variables of one exchanger, with units.
HX_DESIGN_VARIABLES = {"s": "mm", "L": "m"}
#: Fin dimensions held fixed in the mission design (at the per-HX optimum).
FIXED_DIMENSIONS = tuple(d for d in FIN_DIMENSIONS if d != "s")


def read_hx_sizes(path, method="global", ids=None):
    """Read the per-HX designs from an ``hx_sizing.json``, every value checked
    (:func:`t2t_mdao.config.data.read_hx_sizes`, which the mission-case loader calls too).

    Returns
    -------
    dict
        ``{id: {"s": (2,), "h": (2,), "l": (2,), "t_f": (2,), "t": (2,), "L": float}}`` (mm, m).
    """
    return read_checked_hx_sizes(path, method=method, ids=ids)


class HXDesignBank(om.Group):
    """The exchangers sized at their design points from the mission design variables.

    Outputs: ``design.hx<id>_s`` (2,) mm and ``design.hx<id>_L`` m (the design variables),
    every :class:`HXSizing` output under ``hx<id>.``, and ``m_hx_total`` (kg).

    Options
    -------
    points : dict of DesignPoint
    designs : dict
        Per-HX designs as returned by :func:`read_hx_sizes` (start values of s and L, fixed
        values of the other fin dimensions).
    settings : SizingSettings
    """

    def initialize(self):
        self.options.declare("points", types=dict, desc="design points by HX id")
        self.options.declare("designs", types=dict, desc="per-HX designs by HX id")
        self.options.declare("settings", desc="SizingSettings of the exchangers")

    def setup(self):
        points, designs, st = (self.options[k] for k in ("points", "designs", "settings"))
        ivc = self.add_subsystem("design", om.IndepVarComp())
        dpc = self.add_subsystem("design_points", om.IndepVarComp())
        for hx_id, dp in points.items():
            d = designs[hx_id]
            g = f"hx{hx_id}"
            ivc.add_output(f"{g}_s", val=d["s"], units="mm",
                           desc=f"fin channel width (cold, hot) of HX {hx_id}")
            ivc.add_output(f"{g}_L", val=d["L"], units="m", desc=f"core length of HX {hx_id}")
            for dim in FIXED_DIMENSIONS:
                ivc.add_output(f"{g}_{dim}", val=d[dim], units="mm",
                               desc=f"{dim} (cold, hot) of HX {hx_id}, held at its per-HX optimum")
            for name, val, units in (("T_in", dp.T_in, "K"), ("mdot", dp.mdot, "kg/s"),
                                     ("P", dp.P, "Pa"), ("Q", dp.Q, "W")):
                dpc.add_output(f"{g}_{name}", val=val, units=units,
                               desc=f"design-point {name} of HX {hx_id}")
                self.connect(f"design_points.{g}_{name}", f"{g}.{name}")
            self.add_subsystem(g, HXSizing(fluids=dp.fluids, **st.hx_options()))
            for dim in ("s", "L") + FIXED_DIMENSIONS:
                self.connect(f"design.{g}_{dim}", f"{g}.{dim}")
        ids = list(points)
        total = self.add_subsystem("total", om.AddSubtractComp())
        total.add_equation("m_hx_total", [f"m_{i}" for i in ids], units="kg",
                           desc="total mass of the exchangers")
        for i in ids:
            self.connect(f"hx{i}.m_hx", f"total.m_{i}")
        self.promotes("total", outputs=["m_hx_total"])
