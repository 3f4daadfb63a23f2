"""Thermally perfect gas properties of dry air and lean combustion products.

Molar masses and gas constants of air and of the C12H23 fuel surrogate, the c_p fits
(air, and the reaction term per kilogram of fuel) and their integrals: sensible enthalpy
``h`` and entropy function ``phi`` relative to 298.15 K. :class:`Gas` evaluates them, with
gradients, for a temperature Jet and an optional fuel-air ratio Jet; :func:`air_cp` and
:func:`products_cp` are plain-array versions for tests and reports.
"""

import numpy as np

from t2t_mdao.components.constants import P_STD, R_UNIVERSAL
from t2t_mdao.components.propulsion.turbofan.jets import Jet, _dmul, _dsum, jlog

#: Molar masses, kg/mol: dry air (N2 0.78084, O2 0.20946, Ar + CO2 0.0097, as fluids.Air)
#: and the C12H23 fuel surrogate (IUPAC 2013 standard atomic weights).
M_AIR_TF = 0.78084 * 28.0134e-3 + 0.20946 * 31.9988e-3 + 0.00970 * 39.948e-3
M_FUEL = 12 * 12.0107e-3 + 23 * 1.00794e-3
#: Moles of gas per kilogram: air, and the change per kilogram of fuel burned
#: (12 CO2 + 11.5 H2O - 17.75 O2 per mole of C12H23).
N_AIR = 1.0 / M_AIR_TF
N_DELTA = (12.0 + 11.5 - 17.75) / M_FUEL
R_AIR_TF = R_UNIVERSAL * N_AIR
#: Stoichiometric fuel-air ratio of C12H23 in this air.
FAR_STOICH = M_FUEL / (17.75 / 0.20946 * M_AIR_TF)
T_REF = 298.15  #: reference temperature of sensible enthalpy and entropy, K
T_MIN_GAS, T_MAX_GAS = 180.0, 2300.0  #: validity range of the gas fits (fitted 200-2200 K)

# c_p = sum_k c_k (T/1000)**k, J/(kg K): air per kg of air; reaction term per kg of fuel.
_CP_AIR = np.array([994.864658136214, 208.978947892179, -1686.101829335114, 5560.885441749283,
                    -7988.563569795064, 6194.30540732228, -2719.479794369161, 638.479286149444,
                    -62.441565032699])
_CP_DELTA = np.array([445.490257903837, 6789.667228017895, -7474.670789157926,
                      -866.829322643414, 13313.23555005486, -15608.19527855456,
                      8461.773138722581, -2274.829671739019, 245.156598008302])


def _gas_tables():
    k = np.arange(9)
    c = np.vstack([_CP_AIR, _CP_DELTA])  # (2, 9)
    tr = T_REF / 1000.0
    # h = 1000 sum c_k tau^(k+1)/(k+1); phi = c_0 ln tau + sum_{k>=1} c_k tau^k / k
    hc = 1000.0 * c / (k + 1)
    pc = c[:, 1:] / k[1:]
    dc = c[:, 1:] * k[1:] / 1000.0  # dcp/dT
    h_ref = hc @ tr ** (k + 1)
    p_ref = c[:, 0] * np.log(tr) + pc @ tr ** k[1:]
    # one matrix acting on the powers tau^0..tau^9 gives cp, h (without ref), phi-part, dcp
    M = np.zeros((8, 10))
    M[0:2, 0:9] = c
    M[2:4, 1:10] = hc
    M[4:6, 1:9] = pc
    M[6:8, 0:8] = dc
    return M, h_ref, p_ref, c[:, 0]


_GAS_M, _GAS_HREF, _GAS_PREF, _GAS_C0 = _gas_tables()


def _gas_arrays(T):
    """Rows cp_a, cp_d, h_a, h_d, phi_a, phi_d, dcp_a, dcp_d at temperatures T (array)."""
    T = np.atleast_1d(T)
    tau = T * 1e-3
    P = np.empty((10,) + T.shape, dtype=np.result_type(T, float))
    P[0] = 1.0
    for i in range(1, 10):
        P[i] = P[i - 1] * tau
    out = _GAS_M @ P
    out[2:4] -= _GAS_HREF[:, None]
    lt = np.log(tau)
    out[4] += _GAS_C0[0] * lt - _GAS_PREF[0]
    out[5] += _GAS_C0[1] * lt - _GAS_PREF[1]
    return out


class Gas:
    """Sensible properties of air (``f is None``) or products at fuel-air ratio ``f``.

    Attributes (Jets, per kg of mixture, evaluated on first use): ``h`` (J/kg, 0 at
    298.15 K), ``phi`` (J/(kg K), ``int c_p/T dT`` from 298.15 K), ``cp`` (J/(kg K)),
    ``R`` (J/(kg K)); ``T`` the temperature Jet.
    """

    __slots__ = ("T", "f", "_a", "_w", "_h", "_phi", "_cp", "_R")

    def __init__(self, T, f=None):
        self.T, self.f = T, f
        self._a = _gas_arrays(T.v)
        self._w = None if f is None else 1.0 / (1.0 + f.v)
        self._h = self._phi = self._cp = self._R = None

    def _mix(self, i, j, dT):
        """Jet of the mixture property from rows i (air) and j (reaction) of the tables;
        ``dT`` the value of its temperature derivative."""
        a, T, f = self._a, self.T, self.f
        if f is None:
            return Jet(a[i], _dmul(T.d, dT))
        w = self._w
        return Jet((a[i] + f.v * a[j]) * w,
                   _dsum(_dmul(T.d, dT), _dmul(f.d, (a[j] - a[i]) * w * w)))

    @property
    def cp_value(self):
        a = self._a
        return a[0] if self.f is None else (a[0] + self.f.v * a[1]) * self._w

    @property
    def h(self):
        if self._h is None:
            self._h = self._mix(2, 3, self.cp_value)
        return self._h

    @property
    def phi(self):
        if self._phi is None:
            self._phi = self._mix(4, 5, self.cp_value / self.T.v)
        return self._phi

    @property
    def cp(self):
        if self._cp is None:
            a = self._a
            dcp = a[6] if self.f is None else (a[6] + self.f.v * a[7]) * self._w
            self._cp = self._mix(0, 1, dcp)
        return self._cp

    @property
    def R(self):
        if self._R is None:
            if self.f is None:
                self._R = Jet(R_AIR_TF + 0.0 * self.T.v)
            else:
                w = self._w
                self._R = Jet(R_UNIVERSAL * (N_AIR + self.f.v * N_DELTA) * w,
                              _dmul(self.f.d, R_UNIVERSAL * (N_DELTA - N_AIR) * w * w))
        return self._R

    def gamma(self):
        return self.cp / (self.cp - self.R)


def air_cp(T):
    """c_p of dry air, J/(kg K), at T (array), from the fit (for tests and reports)."""
    return _gas_arrays(np.asarray(T, dtype=float))[0]


def products_cp(T, far):
    """c_p of lean combustion products at fuel-air ratio ``far``, J/(kg K)."""
    a = _gas_arrays(np.asarray(T, dtype=float))
    return (a[0] + far * a[1]) / (1.0 + far)


def _entropy(g, P):
    """Sensible entropy ``phi - R ln(P / P_std)`` of a gas state, J/(kg K)."""
    return g.phi - g.R * jlog(P / P_STD)
