"""Working media of the thermal subsystems (APTMS, FTMS): enthalpy, entropy and inverses.

Every function is vectorized, returns its value together with its analytic derivative(s),
and is complex-step safe (no ``abs``, ``max`` or branches on values; ``np.where`` only on
the real part, with both branches analytic).

Media
-----
A *medium* gives the specific enthalpy ``h(T)`` (J/kg, zero at ``T_REF``), the specific
entropy ``s(T, P)`` (J/(kg K), zero at ``T_REF``, ``P_STD``) and their inverses:

* ``'air'``: dry air as an ideal gas with the NASA-polynomial ``c_p(T)`` of
  :mod:`~t2t_mdao.components.properties.fluids` (valid 200-1000 K); used for fan air, bleed
  air and the air cycle;
* ``'combustion_gas'``: the IPP's hot gas, an ideal gas of constant ``c_p = 1,150 J/(kg K)``
  and the gas constant of air (``gamma = 1.333``; the usual hot-section values of
  Saravanamuttoo et al., *Gas Turbine Theory*), because the air polynomials stop at 1000 K;
* ``'pao'`` and ``'jp8'``: the incompressible liquids of
  :mod:`~t2t_mdao.components.properties.fluids` (linear ``c_p``).

Temperatures are recovered from enthalpy (``T_from_h``) or from the temperature part of the
entropy (``T_from_s0``) by a fixed number of Newton steps from a good start: quadratic
convergence makes six steps exact to machine precision for every state these models reach,
and the iteration runs in complex arithmetic as well, so complex-step derivatives through it
are exact. Analytic partials of the inverse follow from the implicit-function theorem
(``dT/dh = 1/c_p``).
"""

import numpy as np

from t2t_mdao.components.constants import P_STD, R_AIR
from t2t_mdao.components.properties.fluids import T_REF, get_fluid

_NEWTON_STEPS = 6


# ------------------------------------------------------------------------------------------
# media
# ------------------------------------------------------------------------------------------
class Medium:
    """A working fluid seen by the cycle components: h(T), s(T, P) and their inverses."""

    name = "medium"
    is_gas = False
    R = 0.0  #: specific gas constant, J/(kg K) (0 for liquids)

    def h(self, T):
        """Enthalpy relative to T_REF, J/kg, and ``c_p`` = dh/dT."""
        raise NotImplementedError

    def dcp(self, T):
        """d c_p / dT, J/(kg K**2)."""
        raise NotImplementedError

    def s0(self, T):
        """Temperature part of the entropy, ``int c_p/T dT`` from T_REF, and ``c_p/T``."""
        raise NotImplementedError

    def s(self, T, P=P_STD):
        """Entropy ``s0(T) - R ln(P/P_STD)``; returns ``(s, ds/dT, ds/dP)``."""
        s0, ds = self.s0(T)
        if self.is_gas:
            return s0 - self.R * np.log(P / P_STD), ds, -self.R / P
        return s0, ds, 0.0 * ds

    def _guess(self, T):
        return T_REF + 0.0 * T

    def T_from_h(self, h, T_guess=None):
        """Temperature of enthalpy ``h`` (Newton; exact for complex inputs too)."""
        T = self._start(h, T_guess, lambda x: self.h(x)[1])
        for _ in range(_NEWTON_STEPS):
            hv, cp = self.h(T)
            T = T - (hv - h) / cp
        return T

    def T_from_s0(self, s0, T_guess=None):
        """Temperature whose entropy function ``s0(T)`` equals ``s0`` (Newton)."""
        if T_guess is None:
            cp_ref = self.h(T_REF)[1]
            T = T_REF * np.exp(s0 / cp_ref)
        else:
            T = T_guess + 0.0 * s0
        for _ in range(_NEWTON_STEPS):
            sv, dsdT = self.s0(T)
            T = T - (sv - s0) / dsdT
        return T

    def _start(self, h, T_guess, cp_fun):
        if T_guess is not None:
            return T_guess + 0.0 * h
        return T_REF + h / cp_fun(T_REF)


class _FluidMedium(Medium):
    """A medium backed by a :mod:`~t2t_mdao.components.properties.fluids` fluid (air, PAO, JP-8)."""

    def __init__(self, fluid_name):
        self.fluid = get_fluid(fluid_name)
        self.name = fluid_name
        self.is_gas = self.fluid.is_gas
        self.R = R_AIR if self.is_gas else 0.0

    def h(self, T):
        return self.fluid.enthalpy(T)

    def dcp(self, T):
        return self.fluid.cp(T)[1]

    def s0(self, T):
        s, dsdT, _ = self.fluid.entropy(T, P_STD)
        return s, dsdT


class ConstantCpGas(Medium):
    """Ideal gas of constant ``c_p`` (the IPP combustion gas)."""

    is_gas = True

    def __init__(self, name="combustion_gas", cp=1150.0, R=R_AIR):
        self.name, self.cp, self.R = name, cp, R

    def h(self, T):
        return self.cp * (T - T_REF), self.cp + 0.0 * T

    def dcp(self, T):
        return 0.0 * T

    def s0(self, T):
        return self.cp * np.log(T / T_REF), self.cp / T


_MEDIA = {}


def get_medium(name, **kwargs):
    """The :class:`Medium` called ``name``: ``'air'``, ``'pao'``, ``'jp8'``, ``'combustion_gas'``.

    ``combustion_gas`` takes an optional ``cp`` (J/(kg K)).
    """
    key = (name, tuple(sorted(kwargs.items())))
    if key not in _MEDIA:
        if name == "combustion_gas":
            _MEDIA[key] = ConstantCpGas(**kwargs)
        elif name in ("air", "pao", "jp8"):
            _MEDIA[key] = _FluidMedium(name)
        else:
            raise ValueError(f"medium '{name}' is unknown; allowed: air, pao, jp8, combustion_gas")
    return _MEDIA[key]


__all__ = ["Medium", "ConstantCpGas", "get_medium", "T_REF"]
