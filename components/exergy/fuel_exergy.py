"""Flow exergy of the fuel, H* (docs/model.md §8.2).

Default: the lower heating value of JP-8 (43.2 MJ/kg). Option ``'surrogate'``: the Gibbs
energy of complete combustion of a JP-8 surrogate mixture at the dead state (T0, P0),

    H* = [ sum_i x_i (-dG_r,i(T0, P0)) + R T0 sum_i x_i ln x_i ] / sum_i x_i M_i

with, per compound C_aH_b + (a + b/4) O2 -> a CO2 + (b/2) H2O(g) (ideal gases):

    dG_r(T0, P0) = dH_r(T0) - T0 dS_r(T0) + dn R T0 ln(P0 / P_std),   dn = b/4 - 1
    dH_r(T0) = dH_r(298.15) + int dCp dT,   dS_r(T0) = dS_r(298.15) + int dCp / T dT

``dG_r(298.15)`` from the tabulated formation Gibbs energies of the surrogate
(``cases/data/jp8_surrogate.csv``: Gibbs energies "as tabulated", per kg); ``dH_r(298.15)``
from gas-phase formation enthalpies (``cases/data/jp8_surrogate_thermo.csv``, NIST Chemistry
WebBook); CO2, H2O and O2 heat capacities from the NASA 7-coefficient polynomials (Burcat &
Ruscic 2005), the compounds' ideal-gas heat capacity held at its 298 K value (NIST) -- the
c_p integrals shift H* by well under 0.1 % over the mission's temperatures. The fuel enters
as a vapour (the tabulated formation data are gas-phase values); the term in
``sum x_i ln x_i`` is the (negative) exergy of mixing the surrogate's components.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import LHV_JP8, P_STD, R_UNIVERSAL, T_STD
from t2t_mdao.components.variables import add_shared_input

# formation data at 298.15 K, J/mol
DH_F = {"CO2": -393.51e3, "H2O": -241.826e3}
DG_F = {"CO2": -394.36e3, "H2O": -228.57e3}
# NASA 7-coefficient cp/R polynomials a1..a5 (200-1000 K), Burcat
NASA_CP = {
    "CO2": np.array([2.35677352, 8.98459677e-03, -7.12356269e-06, 2.45919022e-09, -1.43699548e-13]),
    "H2O": np.array([4.19864056, -2.03643410e-03, 6.52040211e-06, -5.48797062e-09, 1.77197817e-12]),
    "O2": np.array([3.78245636, -2.99673416e-03, 9.84730201e-06, -9.68129509e-09, 3.24372837e-12]),
}
FUEL_EXERGY_MODELS = ("lhv", "surrogate")

#: Physical range of each numeric column of the surrogate table (``jp8_surrogate.csv``), as
#: keyword arguments of a range check: liquid hydrocarbons are 600-1000 kg/m^3, the C7-C16
#: compounds of a jet-fuel surrogate 98-230 g/mol, their tabulated formation Gibbs energies a
#: few hundred to ~1,300 kJ/kg (the limits only catch units and typing mistakes).
SURROGATE_RANGES = {
    "density_kg_m3": dict(lo=0.0, hi=2000.0, lo_open=True),
    "molar_mass_g_mol": dict(lo=0.0, hi=1000.0, lo_open=True),
    "mole_fraction": dict(lo=0.0, hi=1.0, lo_open=True),
    "dg_f0_kJ_per_kg_as_tabulated": dict(lo=-1.0e5, hi=1.0e5),
}
#: Physical range of each numeric column of the formation-data table
#: (``jp8_surrogate_thermo.csv``): gas-phase formation enthalpies of hydrocarbons are
#: -400..+100 kJ/mol, ideal-gas heat capacities at 298 K 100-400 J/(mol K).
THERMO_RANGES = {
    "dh_f0_gas_kJ_per_mol": dict(lo=-1.0e4, hi=1.0e4),
    "cp_gas_298_J_per_mol_K": dict(lo=0.0, hi=2000.0, lo_open=True),
}
#: Largest allowed ``|sum of the mole fractions - 1|`` (the mixture is normalized to sum 1).
#: The specification's fractions are given to two decimals and sum to 0.99: rounding six
#: fractions to 0.01 moves the sum by up to 0.03, a typing mistake (a lost compound or digit)
#: by more.
MOLE_FRACTION_SUM_TOL = 0.02


def check_mole_fractions(x):
    """The mole fractions ``x`` (finite, in ``(0, 1]``) sum to 1 within
    :data:`MOLE_FRACTION_SUM_TOL`; raises a one-line ``ValueError`` otherwise."""
    x = np.asarray(x, dtype=float)
    if x.size == 0 or not np.all(np.isfinite(x)) or np.any(x <= 0.0) or np.any(x > 1.0):
        raise ValueError(f"mole fractions {x.tolist()} must be finite numbers in (0, 1]")
    total = float(x.sum())
    if abs(total - 1.0) > MOLE_FRACTION_SUM_TOL:
        raise ValueError(f"the mole fractions sum to {total:.6g}; allowed "
                         f"{1.0 - MOLE_FRACTION_SUM_TOL:g} <= sum <= "
                         f"{1.0 + MOLE_FRACTION_SUM_TOL:g}")
    return x


def _cp_integrals(a, T):
    """Polynomial cp/R = sum a_k T^k: return int_298^T cp dT / R and int cp/T dT / R."""
    k = np.arange(5)
    Tr = T_STD
    h = sum(a[i] / (i + 1) * (T ** (i + 1) - Tr ** (i + 1)) for i in k)
    s = a[0] * np.log(T / Tr) + sum(a[i] / i * (T**i - Tr**i) for i in k[1:])
    return h, s


def parse_formula(formula):
    """``'C12H26'`` -> (12, 26)."""
    import re

    m = re.fullmatch(r"C(\d*)H(\d*)", formula.strip())
    if not m:
        raise ValueError(f"formula {formula!r} is not of the form CaHb")
    return int(m.group(1) or 1), int(m.group(2) or 1)


class SurrogateFuel:
    """Thermochemistry of a C_aH_b surrogate mixture (see the module docstring).

    Parameters
    ----------
    compounds : list of dict
        Each with ``formula``, ``molar_mass_g_mol``, ``mole_fraction``,
        ``dg_f0_kJ_per_kg_as_tabulated``, ``dh_f0_gas_kJ_per_mol``, ``cp_gas_298_J_per_mol_K``
        (checked cell by cell by :func:`~t2t_mdao.config.data.read_jp8_surrogate`; here only
        the mole fractions, :func:`check_mole_fractions`).
    """

    def __init__(self, compounds):
        self.ab = np.array([parse_formula(c["formula"]) for c in compounds], dtype=float)
        self.M = np.array([float(c["molar_mass_g_mol"]) for c in compounds]) * 1e-3  # kg/mol
        x = check_mole_fractions([float(c["mole_fraction"]) for c in compounds])
        self.x = x / x.sum()
        dgf = np.array([float(c["dg_f0_kJ_per_kg_as_tabulated"]) for c in compounds]) * 1e3 * self.M
        dhf = np.array([float(c["dh_f0_gas_kJ_per_mol"]) for c in compounds]) * 1e3
        self.cp_fuel = np.array([float(c["cp_gas_298_J_per_mol_K"]) for c in compounds])
        a, b = self.ab.T
        self.dH298 = a * DH_F["CO2"] + 0.5 * b * DH_F["H2O"] - dhf
        self.dG298 = a * DG_F["CO2"] + 0.5 * b * DG_F["H2O"] - dgf
        self.dS298 = (self.dH298 - self.dG298) / T_STD
        self.dn = b / 4.0 - 1.0

    @property
    def molar_mass(self):
        """Mean molar mass of the mixture, kg/mol."""
        return float(self.x @ self.M)

    def reaction(self, T, P):
        """Per compound (axis 1) and node (axis 0): dG_r, and d dG_r/dT, d dG_r/dP (J/mol)."""
        T = np.atleast_1d(T)[:, None]
        P = np.atleast_1d(P)[:, None]
        a, b = self.ab.T
        o2 = a + b / 4.0
        h_int = {}
        s_int = {}
        for sp in ("CO2", "H2O", "O2"):
            h_int[sp], s_int[sp] = _cp_integrals(NASA_CP[sp], T)
        dh = R_UNIVERSAL * (a * h_int["CO2"] + 0.5 * b * h_int["H2O"] - o2 * h_int["O2"]) \
            - self.cp_fuel * (T - T_STD)
        ds = R_UNIVERSAL * (a * s_int["CO2"] + 0.5 * b * s_int["H2O"] - o2 * s_int["O2"]) \
            - self.cp_fuel * np.log(T / T_STD)
        dH = self.dH298 + dh
        dS = self.dS298 + ds
        lnp = np.log(P / P_STD)
        dG = dH - T * dS + self.dn * R_UNIVERSAL * T * lnp
        dG_dT = -dS + self.dn * R_UNIVERSAL * lnp
        dG_dP = self.dn * R_UNIVERSAL * T / P
        return dG, dG_dT, dG_dP

    def exergy(self, T, P):
        """H* (J/kg) and its derivatives with respect to T0 and P0."""
        dG, dG_dT, dG_dP = self.reaction(T, P)
        x, Mmix = self.x, self.molar_mass
        mix = R_UNIVERSAL * np.sum(x * np.log(x))
        T = np.atleast_1d(T)
        H = (-(dG @ x) + mix * T) / Mmix
        return H, (-(dG_dT @ x) + mix) / Mmix, -(dG_dP @ x) / Mmix


class FuelExergy(om.ExplicitComponent):
    """Fuel flow exergy H* at every node (docs/model.md §8.2).

    Inputs
    ------
    T0, P0 : (nn,), K, Pa, dead state

    Outputs
    -------
    H_star : (nn,), J/kg
    H_star_over_LHV : (nn,), dimensionless

    Options
    -------
    num_nodes : int
    model : 'lhv' (default) or 'surrogate'
    surrogate : SurrogateFuel or None (required for 'surrogate')
    LHV : float, J/kg
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("model", default="lhv", values=FUEL_EXERGY_MODELS,
                             desc="fuel exergy: LHV or surrogate Gibbs energy")
        self.options.declare(
            "surrogate", default=None, desc="SurrogateFuel of the 'surrogate' model"
        )
        self.options.declare("LHV", default=LHV_JP8, types=float, desc="lower heating value, J/kg")

    def setup(self):
        nn = self.options["num_nodes"]
        if self.options["model"] == "surrogate" and self.options["surrogate"] is None:
            raise ValueError(f"{self.msginfo}: model 'surrogate' needs the surrogate option")
        ar = np.arange(nn)
        add_shared_input(self, "T0", val=288.15 * np.ones(nn))
        self.add_input("P0", val=P_STD * np.ones(nn), units="Pa", desc="dead-state pressure")
        self.add_output("H_star", val=self.options["LHV"] * np.ones(nn), units="J/kg", ref=1e7,
                        desc="fuel flow exergy")
        self.add_output("H_star_over_LHV", val=np.ones(nn), desc="fuel exergy over LHV")
        if self.options["model"] == "surrogate":
            for out in ("H_star", "H_star_over_LHV"):
                self.declare_partials(out, ["T0", "P0"], rows=ar, cols=ar)

    def compute(self, inputs, outputs):
        if self.options["model"] == "lhv":
            outputs["H_star"] = self.options["LHV"]
            outputs["H_star_over_LHV"] = 1.0
            return
        H, _, _ = self.options["surrogate"].exergy(inputs["T0"], inputs["P0"])
        outputs["H_star"] = H
        outputs["H_star_over_LHV"] = H / self.options["LHV"]

    def compute_partials(self, inputs, partials):
        if self.options["model"] == "lhv":
            return
        _, dT, dP = self.options["surrogate"].exergy(inputs["T0"], inputs["P0"])
        L = self.options["LHV"]
        partials["H_star", "T0"] = dT
        partials["H_star", "P0"] = dP
        partials["H_star_over_LHV", "T0"] = dT / L
        partials["H_star_over_LHV", "P0"] = dP / L
