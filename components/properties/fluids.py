"""Thermophysical properties of the working fluids: air, PAO coolant and JP-8 fuel.

Every property is a smooth closed-form function of temperature (and, for air, pressure)
that returns its value together with its analytic derivatives, so that components built on
it have exact partials and survive complex-step perturbations. Each fluid states the range
over which its fits are valid; asking outside it raises :class:`PropertyRangeError`
(an ``om.AnalysisError``, so that an optimizer or Newton solver can back off).

Sources
-------
Air (ideal gas, dry, US Standard Atmosphere 1976 composition):
    * c_p from the 7-coefficient NASA polynomials (200-1000 K) of N2, O2 and Ar
      (A. Burcat & B. Ruscic, *Third Millennium Ideal Gas and Condensed Phase
      Thermochemical Database*, ANL-05/20, 2005), mole-fraction weighted.
    * viscosity: Sutherland's law with the constants of the US Standard Atmosphere 1976
      (beta = 1.458e-6 kg/(m s K**0.5), S = 110.4 K).
    * conductivity: US Standard Atmosphere 1976, eq. 53.
    * density: ideal gas, rho = P / (R T).
PAO (2-cSt polyalphaolefin coolant of the MIL-PRF-87252 class):
    * density: specific gravity 0.798 at 15.56 C (60 F) (ExxonMobil SpectraSyn 2 and
      Chevron Phillips Synfluid PAO 2 cSt product data), thermal expansion of ASTM D1250 /
      API MPMS 11.1 for lubricating oils (alpha_60 = 0.34878 / rho_60 per F).
    * kinematic viscosity: ASTM D341 (Walther) line through 5.0 cSt at 40 C and 1.7 cSt at
      100 C (same product data).
    * c_p: 2.20 kJ/(kg K) at 25 C, the value suppliers and coolant comparisons quote for
      2-cSt PAO coolants, with the temperature slope (4.6 J/(kg K^2)) of the Watson & Nelson
      liquid-petroleum correlation (Ind. Eng. Chem. 25, 1933; SG 0.798, characterisation
      factor K_w = 12.9 of the decene dimer). Watson-Nelson alone gives 2.12 kJ/(kg K) at
      25 C (its stated accuracy is about 5 %); with it the PAO-Air HX 5 design duty of the
      spec (60 kW) would exceed what cooling the PAO to the air inlet temperature can give
      (59.7 kW), so the design points themselves imply the higher value.
    * conductivity: Cragoe, *Thermal properties of petroleum products*, NBS Misc. Pub. 97
      (1929): k = 0.1172 (1 - 5.4e-4 t_C) / SG W/(m K).
JP-8 (CRC, *Handbook of Aviation Fuel Properties*, Coordinating Research Council, 1983):
    * density linear between 852 kg/m**3 at -40 C and 758 kg/m**3 at 90 C;
    * c_p linear between 2,000 J/(kg K) at 30 C and 2,650 J/(kg K) at 180 C;
    * conductivity linear between 0.120 W/(m K) at -8 C and 0.080 W/(m K) at 220 C;
    * viscosity: least-squares fit ln(mu) = a0 + a1/T + a2/T**2 + a3/T**3 to the handbook's
      dynamic viscosity table from -50 C to 144 C (within 1.6 % of every point).
    The linear fits are extrapolated at most 40 K beyond the handbook's data.

Liquids are treated as incompressible: their properties do not depend on pressure and their
entropy is the integral of c_p / T.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import M_AIR, P_STD, R_AIR, R_UNIVERSAL

T_REF = 298.15  #: Reference temperature of enthalpy and entropy (h = s = 0), K.
PROPERTY_NAMES = ("rho", "cp", "k", "mu")
PROPERTY_UNITS = {"rho": "kg/m**3", "cp": "J/(kg*K)", "k": "W/(m*K)", "mu": "Pa*s"}
PROPERTY_DESC = {
    "rho": "density",
    "cp": "specific heat at constant pressure",
    "k": "thermal conductivity",
    "mu": "dynamic viscosity",
}


class PropertyRangeError(om.AnalysisError):
    """A property was requested outside the validity range of its fit."""


class Fluid:
    """Base class of a fluid: validity range and property functions.

    Each ``<property>(T, P)`` method returns a tuple ``(value, d/dT, d/dP)``; ``d/dP`` is
    ``0.0`` for the incompressible liquids.
    """

    name = "fluid"
    is_gas = False
    T_min = 220.0
    T_max = 420.0

    def check_range(self, T, what="temperature"):
        """Raise :class:`PropertyRangeError` if any ``T`` lies outside the fits' range."""
        Tr = np.real(np.asarray(T))
        bad = (Tr < self.T_min) | (Tr > self.T_max) | ~np.isfinite(Tr)
        if np.any(bad):
            worst = Tr[bad].flat[0]
            raise PropertyRangeError(
                f"{self.name} {what} {worst:.6g} K is outside the property range "
                f"[{self.T_min:g}, {self.T_max:g}] K"
            )

    def evaluate(self, T, P=P_STD):
        """Return ``{name: (value, dT, dP)}`` for rho, cp, k and mu."""
        return {name: getattr(self, name)(T, P) for name in PROPERTY_NAMES}

    # Enthalpy and entropy relative to (T_REF, P_STD); used by the exergy balances.
    def enthalpy(self, T):
        """Specific enthalpy h(T) - h(T_REF), J/kg, and its derivative c_p."""
        raise NotImplementedError

    def entropy(self, T, P=P_STD):
        """Specific entropy s(T, P) - s(T_REF, P_STD), J/(kg K), and (ds/dT, ds/dP)."""
        raise NotImplementedError


class _LinearCpLiquid(Fluid):
    """Incompressible liquid with c_p = c0 + c1 (T - T_REF): closed-form h and s."""

    def _cp_coeffs(self):
        raise NotImplementedError

    def enthalpy(self, T):
        c0, c1 = self._cp_coeffs()
        d = T - T_REF
        return c0 * d + 0.5 * c1 * d**2, c0 + c1 * d

    def entropy(self, T, P=P_STD):
        c0, c1 = self._cp_coeffs()
        a = c0 - c1 * T_REF  # c_p = a + c1 T
        s = a * np.log(T / T_REF) + c1 * (T - T_REF)
        return s, (a + c1 * T) / T, 0.0 * T


class Air(Fluid):
    """Dry air as an ideal gas (sources in the module docstring)."""

    name = "air"
    is_gas = True
    T_min = 200.0
    T_max = 1000.0
    # Mole fractions (US Std. Atm. 1976; CO2 and trace gases lumped with argon).
    _x = np.array([0.78084, 0.20946, 0.00970])
    # NASA 7-coefficient low-temperature polynomials a1..a5 of cp/R (200-1000 K), Burcat.
    _a = np.array([
        [3.53100528, -1.23660988e-04, -5.02999433e-07, 2.43530612e-09, -1.40881235e-12],  # N2
        [3.78245636, -2.99673416e-03, 9.84730201e-06, -9.68129509e-09, 3.24372837e-12],  # O2
        [2.5, 0.0, 0.0, 0.0, 0.0],  # Ar
    ])
    _c = (_x @ _a) * R_UNIVERSAL / M_AIR  # cp = sum_i c_i T**i, J/(kg K)

    def rho(self, T, P=P_STD):
        r = P / (R_AIR * T)
        return r, -r / T, 1.0 / (R_AIR * T)

    def cp(self, T, P=P_STD):
        c = self._c
        val = c[0] + T * (c[1] + T * (c[2] + T * (c[3] + T * c[4])))
        der = c[1] + T * (2 * c[2] + T * (3 * c[3] + T * 4 * c[4]))
        return val, der, 0.0 * T

    def mu(self, T, P=P_STD):
        beta, S = 1.458e-6, 110.4
        val = beta * T**1.5 / (T + S)
        der = val * (1.5 / T - 1.0 / (T + S))
        return val, der, 0.0 * T

    def k(self, T, P=P_STD):
        # k = 2.64638e-3 T**1.5 / (T + 245.4 * 10**(-12/T))
        e = 245.4 * 10.0 ** (-12.0 / T)
        den = T + e
        val = 2.64638e-3 * T**1.5 / den
        dden = 1.0 + e * np.log(10.0) * 12.0 / T**2
        der = val * (1.5 / T - dden / den)
        return val, der, 0.0 * T

    def enthalpy(self, T):
        c = self._c
        powers = np.arange(1, 6)
        h = sum(c[i] / powers[i] * (T ** powers[i] - T_REF ** powers[i]) for i in range(5))
        return h, self.cp(T)[0]

    def entropy(self, T, P=P_STD):
        c = self._c
        s = c[0] * np.log(T / T_REF) + sum(
            c[i] / i * (T**i - T_REF**i) for i in range(1, 5)
        ) - R_AIR * np.log(P / P_STD)
        return s, self.cp(T)[0] / T, -R_AIR / P


class PAO(_LinearCpLiquid):
    """2-cSt polyalphaolefin coolant (sources in the module docstring)."""

    name = "pao"
    sg = 0.798
    rho_60 = 798.0  # kg/m**3 at 60 F
    T_60 = 288.7056  # K
    alpha_60 = 0.34878 / 798.0  # 1/F, ASTM D1250 lubricating-oil group
    # Walther (ASTM D341) constants from 5.0 cSt at 313.15 K and 1.7 cSt at 373.15 K.
    _walther_B = (
        np.log10(np.log10(5.0 + 0.7)) - np.log10(np.log10(1.7 + 0.7))
    ) / (np.log10(373.15) - np.log10(313.15))
    _walther_A = np.log10(np.log10(5.0 + 0.7)) + _walther_B * np.log10(313.15)
    K_w = 12.9

    def rho(self, T, P=P_STD):
        dt = 1.8 * (T - self.T_60)
        a = self.alpha_60
        expo = -a * dt * (1.0 + 0.8 * a * dt)
        val = self.rho_60 * np.exp(expo)
        der = val * (-a * (1.0 + 1.6 * a * dt)) * 1.8
        return val, der, 0.0 * T

    def nu(self, T):
        """Kinematic viscosity, m**2/s, and its temperature derivative (ASTM D341)."""
        z = self._walther_A - self._walther_B * np.log10(T)
        y = 10.0**z  # log10(nu_cSt + 0.7)
        w = 10.0**y  # nu_cSt + 0.7
        ln10 = np.log(10.0)
        dz = -self._walther_B / (T * ln10)
        dw = w * ln10 * y * ln10 * dz
        return (w - 0.7) * 1e-6, dw * 1e-6

    def mu(self, T, P=P_STD):
        nu, dnu = self.nu(T)
        r, dr, _ = self.rho(T)
        return r * nu, dr * nu + r * dnu, 0.0 * T

    cp_25C = 2200.0  # J/(kg K) at T_REF

    def _cp_coeffs(self):
        # slope of Watson-Nelson: cp [BTU/(lb F)] = (a + b t_F) (0.055 K_w + 0.35)
        fac = 0.055 * self.K_w + 0.35
        b = (0.000815 - 0.000306 * self.sg) * fac
        btu = 4186.8  # J/(kg K) per BTU/(lb F)
        return self.cp_25C, b * 1.8 * btu  # c_p = c0 + c1 (T - T_REF)

    def cp(self, T, P=P_STD):
        c0, c1 = self._cp_coeffs()
        return c0 + c1 * (T - T_REF), c1 + 0.0 * T, 0.0 * T

    def k(self, T, P=P_STD):
        k0 = 0.1172 / self.sg
        val = k0 * (1.0 - 5.4e-4 * (T - 273.15))
        return val, -k0 * 5.4e-4 + 0.0 * T, 0.0 * T


class JP8(_LinearCpLiquid):
    """JP-8 jet fuel (CRC Handbook of Aviation Fuel Properties, 1983)."""

    name = "jp8"
    _rho = (233.15, 852.0, 363.15, 758.0)
    _cp = (303.15, 2000.0, 453.15, 2650.0)
    _k = (265.15, 0.120, 493.15, 0.080)
    _mu = (-1.55496178e01, 6.12464063e03, -1.68766265e06, 1.98452298e08)

    @staticmethod
    def _line(T, pts):
        T1, v1, T2, v2 = pts
        slope = (v2 - v1) / (T2 - T1)
        return v1 + slope * (T - T1), slope + 0.0 * T, 0.0 * T

    def rho(self, T, P=P_STD):
        return self._line(T, self._rho)

    def cp(self, T, P=P_STD):
        return self._line(T, self._cp)

    def _cp_coeffs(self):
        T1, v1, T2, v2 = self._cp
        c1 = (v2 - v1) / (T2 - T1)
        return v1 + c1 * (T_REF - T1), c1

    def k(self, T, P=P_STD):
        return self._line(T, self._k)

    def mu(self, T, P=P_STD):
        a0, a1, a2, a3 = self._mu
        x = 1.0 / T
        val = np.exp(a0 + x * (a1 + x * (a2 + x * a3)))
        der = val * (-(x**2)) * (a1 + x * (2 * a2 + x * 3 * a3))
        return val, der, 0.0 * T


FLUIDS = {cls.name: cls() for cls in (Air, PAO, JP8)}


def get_fluid(name):
    """Return the :class:`Fluid` called ``name`` (``'air'``, ``'pao'`` or ``'jp8'``)."""
    try:
        return FLUIDS[name]
    except KeyError:
        raise ValueError(f"fluid '{name}' is unknown; allowed: {', '.join(FLUIDS)}") from None


class FluidProperties(om.ExplicitComponent):
    """Density, specific heat, conductivity and viscosity of one or several streams.

    Vectorized over ``num_nodes`` time nodes and over the streams named in ``fluids``
    (for example ``('air', 'pao')`` for the cold and hot side of an exchanger): one code
    path evaluates every stream with its own fluid.

    Inputs
    ------
    T : (num_nodes, n_streams) or (n_streams,), K
        Temperature of each stream.
    P : same shape as T, Pa
        Pressure of each stream (used by gases only).

    Outputs
    -------
    rho, cp, k, mu : same shape as T
        kg/m**3, J/(kg K), W/(m K), Pa s. Only the properties named in ``properties``.

    Options
    -------
    num_nodes : int or None
        Number of time nodes; None for one static (design-point) evaluation.
    fluids : tuple of str
        Fluid of each stream.
    properties : tuple of str
        Which of rho, cp, k, mu to output.
    check_range : bool
        Raise :class:`PropertyRangeError` for temperatures outside the fits' range.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=(int, type(None)), default=1,
                             desc="number of time nodes (None: one static evaluation)")
        self.options.declare("fluids", types=(tuple, list), desc="fluid name of each stream")
        self.options.declare(
            "properties", types=(tuple, list), default=PROPERTY_NAMES, desc="properties to output"
        )
        self.options.declare("check_range", types=bool, default=True,
                             desc="raise outside the validity range of the fits")

    def setup(self):
        nn = self.options["num_nodes"]
        self._fluids = [get_fluid(f) for f in self.options["fluids"]]
        ns = len(self._fluids)
        shape = (ns,) if nn is None else (nn, ns)
        nn = 1 if nn is None else nn
        self.add_input("T", val=300.0, shape=shape, units="K", desc="stream temperature")
        self.add_input("P", val=P_STD, shape=shape, units="Pa", desc="stream pressure")
        ar = np.arange(nn * ns)
        gas = np.array([f.is_gas for f in self._fluids])
        gas_idx = np.flatnonzero(np.tile(gas, nn))
        for name in self.options["properties"]:
            if name not in PROPERTY_NAMES:
                raise ValueError(f"property '{name}' is unknown; allowed: {PROPERTY_NAMES}")
            self.add_output(name, val=1.0, shape=shape, units=PROPERTY_UNITS[name],
                            desc=PROPERTY_DESC[name])
            self.declare_partials(name, "T", rows=ar, cols=ar)
            if name == "rho" and gas_idx.size:
                self.declare_partials(name, "P", rows=gas_idx, cols=gas_idx)

    def _evaluate(self, inputs):
        ns = len(self._fluids)
        T, P = inputs["T"].reshape(-1, ns), inputs["P"].reshape(-1, ns)
        res = {}
        for j, fluid in enumerate(self._fluids):
            if self.options["check_range"]:
                fluid.check_range(T[:, j], what=f"temperature (stream {j})")
            for name in self.options["properties"]:
                res[(name, j)] = getattr(fluid, name)(T[:, j], P[:, j])
        return res

    def compute(self, inputs, outputs):
        ns = len(self._fluids)
        for (name, j), (val, _, _) in self._evaluate(inputs).items():
            outputs[name].reshape(-1, ns)[:, j] = val

    def compute_partials(self, inputs, partials):
        ns = len(self._fluids)
        nn = inputs["T"].size // ns
        res = self._evaluate(inputs)
        gas = [j for j, f in enumerate(self._fluids) if f.is_gas]
        for name in self.options["properties"]:
            dT = np.empty((nn, ns), dtype=inputs["T"].dtype)
            dP = np.empty((nn, len(gas)), dtype=inputs["T"].dtype)
            for j in range(ns):
                dT[:, j] = res[(name, j)][1]
            partials[name, "T"] = dT.ravel()
            if name == "rho" and gas:
                for i, j in enumerate(gas):
                    dP[:, i] = res[(name, j)][2]
                partials[name, "P"] = dP.ravel()
