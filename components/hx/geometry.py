"""Geometry of an offset-strip-fin plate-fin passage (docs/model.md §7.2)."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import DEFAULT_ETA_0, DEFAULT_MATERIAL, MATERIALS

FIN_DIMENSIONS = ("s", "h", "l", "t_f", "t")
FIN_DIMENSION_DESC = {
    "s": "fin channel width (clear spacing between fins)",
    "h": "fin height (clear)",
    "l": "strip length in the flow direction",
    "t_f": "fin thickness",
    "t": "parting-plate thickness",
}
#: Physical range ``(lo, hi)`` of each dimension of an exchanger design: the fin dimensions in
#: mm, the core length ``L`` in m. A value outside is a unit or typing mistake, not a design.
#: From compact plate-fin practice (Kays & London, *Compact Heat Exchangers*, offset-strip
#: surfaces; Shah & Sekulic, *Fundamentals of Heat Exchanger Design*, ch. 8): fin spacing
#: 0.5-6 mm (down to ~0.1 mm for micro surfaces), plate spacings (fin heights) 2-19 mm,
#: strips 2.5-13 mm long (a longer strip tends to a plain fin), fins 0.05-0.3 mm thick (foils
#: down to ~0.02 mm), parting plates 0.5-2 mm, cores of centimetres to a few metres. The
#: upper limits are widened to contain the sizing bounds of ``cases/data/hx_bounds.csv``
#: (parting plates up to 19 mm) and every shipped design.
DESIGN_RANGES = {"s": (0.1, 20.0), "h": (0.5, 50.0), "l": (0.5, 100.0), "t_f": (0.02, 2.0),
                 "t": (0.1, 25.0), "L": (0.005, 5.0)}


#: ``fixed``: a constant overall surface efficiency ``eta_0``; ``variable``: the straight-fin
#: efficiency from the film coefficient (:func:`surface_efficiency`, docs/model.md §7.5).
FIN_EFFICIENCY_MODES = ("fixed", "variable")


#: Per-side inputs of a film-coefficient solve: (name, units, default, description).
FILM_SIDE_INPUTS = (("mdot", "kg/s", 1.0, "mass flow"), ("mu", "Pa*s", 1.8e-5, "viscosity"),
                    ("cp", "J/(kg*K)", 1000.0, "specific heat"),
                    ("k", "W/(m*K)", 0.026, "thermal conductivity"),
                    ("D_h", "m", 2e-3, "hydraulic diameter"),
                    ("alpha", None, 0.2, "s/h"), ("delta", None, 0.1, "t_f/l"),
                    ("gamma", None, 0.2, "t_f/s"))
#: ... and those the variable fin efficiency adds.
FIN_SIDE_INPUTS = (("b", "m", 5e-3, "plate gap"), ("t_f", "m", 1e-4, "fin thickness"),
                   ("phi_fin", None, 0.7, "fin share of the heat-transfer area"))


def add_film_side_inputs(component, extra=()):
    """Add the (2,) side inputs of a film-coefficient solve and the core length ``L``.

    ``FILM_SIDE_INPUTS``, then ``extra`` (same tuples), then ``FIN_SIDE_INPUTS`` when the
    component's ``fin_efficiency`` option is ``'variable'``. Returns the side inputs' names.
    """
    side_inputs = list(FILM_SIDE_INPUTS) + list(extra)
    if component.options["fin_efficiency"] == "variable":
        side_inputs += list(FIN_SIDE_INPUTS)
    for name, units, val, desc in side_inputs:
        component.add_input(name, val=val * np.ones(2), units=units, desc=desc)
    component.add_input("L", val=0.5, units="m", desc="core length in the flow direction")
    return [n for n, *_ in side_inputs]


def declare_fin_efficiency_options(options):
    """Declare ``fin_efficiency``, ``eta_0`` and ``k_metal`` on a component's options."""
    options.declare("fin_efficiency", default="fixed", values=FIN_EFFICIENCY_MODES,
                    desc="fixed eta_0 or straight-fin efficiency from h")
    options.declare("eta_0", default=DEFAULT_ETA_0, types=float,
                    desc="overall surface efficiency (fixed mode)")
    options.declare("k_metal", default=MATERIALS[DEFAULT_MATERIAL]["k"], types=float,
                    desc="fin conductivity, W/(m K) (variable mode)")


def surface_efficiency(u, phi_fin):
    """Overall surface efficiency of a straight fin and its derivatives (docs/model.md §7.5).

    ``eta_f = tanh(u)/u`` with the fin parameter ``u = m b/2``, ``m = sqrt(2 h / (k t_f))``;
    ``eta_0 = 1 - phi_fin (1 - eta_f)``.

    Returns
    -------
    eta0 : array
    dlneta0_dlnu : array
        ``d ln eta_0 / d ln u``.
    dlneta0_dphi : array
        ``d ln eta_0 / d phi_fin``.
    """
    th = np.tanh(u)
    eta_f = th / u
    eta0 = 1.0 - phi_fin * (1.0 - eta_f)
    return eta0, phi_fin * ((1.0 - th**2) - eta_f) / eta0, -(1.0 - eta_f) / eta0


class PlateFinGeometry(om.ExplicitComponent):
    """Derived geometry of the offset-strip-fin passages of every side of an exchanger.

    With fin channel width ``s``, fin height ``h``, strip length ``l``, fin thickness
    ``t_f`` and plate thickness ``t`` (one value per side):

    * plate gap ``b = h + t_f``
    * hydraulic diameter ``D_h = 4 s h l / (2 (s l + h l + t_f h) + t_f s)``
      (Manglik & Bergles 1995)
    * porosity (free-flow over frontal area of the side's passages and plate)
      ``sigma = s (b - t_f) / ((s + t_f)(b + t))``
    * surface density ``beta = 4 sigma / D_h`` (heat-transfer area per core volume)
    * aspect ratios ``alpha = s/h``, ``delta = t_f/l``, ``gamma = t_f/s``
    * fin share of the heat-transfer area ``phi_fin = 2 h (l + t_f) / (2 (s l + h l + t_f h)
      + t_f s)`` (fin faces and edges over the wetted perimeter of the Manglik-Bergles cell)

    Inputs
    ------
    s, h, l, t_f, t : (n_sides,), m

    Outputs
    -------
    b, D_h : (n_sides,), m
    sigma, alpha, delta, gamma, phi_fin : (n_sides,), dimensionless
    beta : (n_sides,), 1/m

    Options
    -------
    n_sides : int
        Number of streams (2 for an exchanger).
    """

    def initialize(self):
        self.options.declare("n_sides", default=2, types=int, desc="number of streams")

    def setup(self):
        ns = self.options["n_sides"]
        defaults = {"s": 1.8e-3, "h": 9e-3, "l": 5e-3, "t_f": 0.5e-3, "t": 18e-3}
        for name in FIN_DIMENSIONS:
            self.add_input(name, val=defaults[name], shape=(ns,), units="m",
                           desc=FIN_DIMENSION_DESC[name])
        outs = (("b", "m", "plate gap h + t_f"), ("D_h", "m", "hydraulic diameter"),
                ("sigma", None, "free-flow to frontal area ratio (porosity)"),
                ("beta", "1/m", "heat-transfer surface area per core volume"),
                ("alpha", None, "fin aspect ratio s/h"), ("delta", None, "fin ratio t_f/l"),
                ("gamma", None, "fin ratio t_f/s"),
                ("phi_fin", None, "fin share of the heat-transfer area"))
        for name, units, desc in outs:
            self.add_output(name, val=0.5, shape=(ns,), units=units, desc=desc)
        ar = np.arange(ns)
        self._deps = {
            "b": ("h", "t_f"), "D_h": ("s", "h", "l", "t_f"),
            "sigma": ("s", "h", "t_f", "t"), "beta": ("s", "h", "l", "t_f", "t"),
            "alpha": ("s", "h"), "delta": ("t_f", "l"), "gamma": ("t_f", "s"),
            "phi_fin": ("s", "h", "l", "t_f"),
        }
        for out, ins in self._deps.items():
            self.declare_partials(out, list(ins), rows=ar, cols=ar)

    @staticmethod
    def _evaluate(s, h, l, tf, t):
        """Return the outputs and their derivatives ``{out: {in: d out/d in}}``."""
        one = np.ones_like(s)
        den = 2.0 * (s * l + h * l + tf * h) + tf * s
        dden = {"s": 2 * l + tf, "h": 2 * l + 2 * tf, "l": 2 * s + 2 * h, "t_f": 2 * h + s}
        Dh = 4 * s * h * l / den
        dnum = {"s": 4 * h * l, "h": 4 * s * l, "l": 4 * s * h, "t_f": 0 * one}
        dDh = {k: (dnum[k] - Dh * dden[k]) / den for k in dden}
        a1, a2 = s + tf, h + tf + t
        sigma = s * h / (a1 * a2)
        dsig = {"s": sigma * (1 / s - 1 / a1), "h": sigma * (1 / h - 1 / a2),
                "t_f": -sigma * (1 / a1 + 1 / a2), "t": -sigma / a2}
        beta = 4 * sigma / Dh
        dbeta = {k: beta * (dsig.get(k, 0 * one) / sigma - dDh.get(k, 0 * one) / Dh)
                 for k in ("s", "h", "l", "t_f", "t")}
        fin = 2 * h * (l + tf)
        phi = fin / den
        dfin = {"s": 0 * one, "h": 2 * (l + tf), "l": 2 * h, "t_f": 2 * h}
        dphi = {k: (dfin[k] - phi * dden[k]) / den for k in dden}
        values = {"b": h + tf, "D_h": Dh, "sigma": sigma, "beta": beta, "alpha": s / h,
                  "delta": tf / l, "gamma": tf / s, "phi_fin": phi}
        derivs = {
            "b": {"h": one, "t_f": one}, "D_h": dDh, "sigma": dsig, "beta": dbeta,
            "alpha": {"s": 1 / h, "h": -s / h**2}, "delta": {"t_f": 1 / l, "l": -tf / l**2},
            "gamma": {"t_f": 1 / s, "s": -tf / s**2}, "phi_fin": dphi,
        }
        return values, derivs

    def compute(self, inputs, outputs):
        values, _ = self._evaluate(*(inputs[n] for n in FIN_DIMENSIONS))
        for name, val in values.items():
            outputs[name] = val

    def compute_partials(self, inputs, partials):
        _, derivs = self._evaluate(*(inputs[n] for n in FIN_DIMENSIONS))
        for out, ins in self._deps.items():
            for name in ins:
                partials[out, name] = derivs[out][name]
