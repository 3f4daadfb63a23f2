"""Offset-strip-fin friction and Colburn factors (Manglik & Bergles 1995).

Manglik, R. M. and Bergles, A. E., "Heat transfer and pressure drop correlations for the
rectangular offset strip fin compact heat exchanger", *Experimental Thermal and Fluid
Science* 10 (1995) 171-180, eqs. 34-35 (laminar, transition and turbulent in one form):

    f = 9.6243 Re**-0.7422 a**-0.1856 d**0.3053 g**-0.2659
        (1 + 7.669e-8 Re**4.429 a**0.920 d**3.767 g**0.236)**0.1
    j = 0.6522 Re**-0.5403 a**-0.1541 d**0.1499 g**-0.0678
        (1 + 5.269e-5 Re**1.340 a**0.504 d**0.456 g**-1.055)**0.1

with a = s/h, d = t_f/l, g = t_f/s. Both factors are products of power laws, so they and
their derivatives are evaluated in logarithms by one function.
"""

import numpy as np
import openmdao.api as om

# (prefactor, exponents of Re, alpha, delta, gamma), (blend factor, blend exponents), power
MB_F = (9.6243, np.array([-0.7422, -0.1856, 0.3053, -0.2659]),
        7.669e-8, np.array([4.429, 0.920, 3.767, 0.236]), 0.1)
MB_J = (0.6522, np.array([-0.5403, -0.1541, 0.1499, -0.0678]),
        5.269e-5, np.array([1.340, 0.504, 0.456, -1.055]), 0.1)


#: Range of the data behind the correlation (Manglik & Bergles 1995, sec. "Correlations":
#: 18 offset-strip-fin cores of Kays & London, Walters, London & Shah and Mochizuki & Yagi):
#: inside it f and j are within about 20 % of the data; outside it they are extrapolated.
MB_RANGE = {"alpha": (0.134, 0.997), "delta": (0.012, 0.048), "gamma": (0.041, 0.121),
            "Re": (120.0, 1.0e4)}


def correlation_range_flags(values):
    """Whether each quantity of ``MB_RANGE`` lies inside the Manglik-Bergles data range.

    Parameters
    ----------
    values : dict
        ``alpha``, ``delta``, ``gamma``, ``Re``: arrays (any shape).

    Returns
    -------
    dict
        ``{name: bool array}``, True where inside.
    """
    return {name: (np.asarray(values[name]) >= lo) & (np.asarray(values[name]) <= hi)
            for name, (lo, hi) in MB_RANGE.items()}


def blended_power_law(log_x, coeffs):
    """Evaluate ``c0 prod(x**a) (1 + c1 prod(x**b))**p`` and its log-derivatives.

    Parameters
    ----------
    log_x : sequence of 4 arrays
        ln Re, ln alpha, ln delta, ln gamma (broadcastable).
    coeffs : tuple
        ``MB_F`` or ``MB_J``.

    Returns
    -------
    value : array
    dlog : list of 4 arrays
        d ln(value) / d ln(x_i).
    """
    c0, a, c1, b, p = coeffs
    base = np.log(c0) + sum(ai * lx for ai, lx in zip(a, log_x))
    z = c1 * np.exp(sum(bi * lx for bi, lx in zip(b, log_x)))
    w = z / (1.0 + z)
    value = np.exp(base + p * np.log1p(z))
    dlog = [ai + p * bi * w for ai, bi in zip(a, b)]
    return value, dlog


def manglik_bergles(Re, alpha, delta, gamma):
    """Fanning friction factor f and Colburn factor j of an offset strip fin.

    Returns
    -------
    f, j : arrays
    dlnf, dlnj : list of 4 arrays
        Logarithmic derivatives with respect to Re, alpha, delta, gamma.
    """
    log_x = [np.log(Re), np.log(alpha), np.log(delta), np.log(gamma)]
    f, dlnf = blended_power_law(log_x, MB_F)
    j, dlnj = blended_power_law(log_x, MB_J)
    return f, j, dlnf, dlnj


def _static_or_nodes(num_nodes, n):
    return (n,) if num_nodes is None else (num_nodes, n)


class ManglikBerglesFactors(om.ExplicitComponent):
    """Friction factor f and Colburn factor j of both sides of an offset-strip-fin core.

    Inputs
    ------
    Re : (num_nodes, n_sides) or (n_sides,), dimensionless
        Reynolds number based on the hydraulic diameter.
    alpha, delta, gamma : (n_sides,), dimensionless
        Fin aspect ratios s/h, t_f/l, t_f/s (static geometry).

    Outputs
    -------
    f, j : same shape as Re, dimensionless

    Options
    -------
    num_nodes : int or None
        Number of time nodes; None for a single static (design-point) evaluation.
    n_sides : int
        Number of streams (2 for an exchanger).
    """

    def initialize(self):
        self.options.declare("num_nodes", default=None, types=(int, type(None)),
                             desc="number of time nodes (None: static design point)")
        self.options.declare("n_sides", default=2, types=int, desc="number of streams")

    def setup(self):
        nn, ns = self.options["num_nodes"], self.options["n_sides"]
        shape = _static_or_nodes(nn, ns)
        nodes = 1 if nn is None else nn
        self.add_input("Re", val=1000.0, shape=shape, desc="Reynolds number")
        for name, desc in (("alpha", "fin aspect ratio s/h"), ("delta", "fin ratio t_f/l"),
                           ("gamma", "fin ratio t_f/s")):
            self.add_input(name, val=0.2, shape=(ns,), desc=desc)
        self.add_output("f", val=0.05, shape=shape, desc="Fanning friction factor")
        self.add_output("j", val=0.01, shape=shape, desc="Colburn factor")
        ar = np.arange(nodes * ns)
        cols_static = np.tile(np.arange(ns), nodes)
        for out in ("f", "j"):
            self.declare_partials(out, "Re", rows=ar, cols=ar)
            self.declare_partials(out, ["alpha", "delta", "gamma"], rows=ar, cols=cols_static)

    def _eval(self, inputs):
        ns = self.options["n_sides"]
        Re = inputs["Re"].reshape(-1, ns)
        return Re, manglik_bergles(Re, inputs["alpha"], inputs["delta"], inputs["gamma"])

    def compute(self, inputs, outputs):
        _, (f, j, _, _) = self._eval(inputs)
        outputs["f"] = f.reshape(outputs["f"].shape)
        outputs["j"] = j.reshape(outputs["j"].shape)

    def compute_partials(self, inputs, partials):
        Re, (f, j, dlnf, dlnj) = self._eval(inputs)
        for out, val, dlog in (("f", f, dlnf), ("j", j, dlnj)):
            partials[out, "Re"] = (val * dlog[0] / Re).ravel()
            for i, name in enumerate(("alpha", "delta", "gamma"), start=1):
                partials[out, name] = (val * dlog[i] / inputs[name]).ravel()
