"""Propulsion subsystem (T2T-SPEC 4): a generic two-spool mixed-flow turbofan.

One :class:`Turbofan` component evaluates the engine at every time node of the mission:
given the flight condition, the thrust the air vehicle needs and what the aircraft takes
from the engine (fan bleed, HPC bleed, HP-shaft power), it returns the fuel flow, the
delivered, maximum and idle thrust, the shortfall, the station states, the bearing/oil heat
and the entropy generated in every component. All cycle parameters live in one place,
:class:`TurbofanParameters`; a case file overrides them (``cases/engine.toml``).

Architecture and stations (SAE ARP755 numbering)::

    0 freestream -> 2 fan face -> fan -> 13 fan exit --+--> fan bleed (aircraft cooling air)
                                                       +--> bypass duct -> 16 --+
                                  -> HPC -> 3 HPC exit --> HPC bleed (aircraft) |
                                  -> combustor -> 4 -> HPT -> 45 -> LPT -> 5    |
                                  -> core duct -> 6 --------------------------- mixer -> 6A
                                  -> tailpipe -> 7 -> convergent nozzle, throat/exit 8 (= 9)

HPT drives the HPC and the HP-shaft power offtake (generator); LPT drives the fan.
The fan bleed is taken from the bypass stream at the fan-exit state, the HPC bleed at the
HPC-exit state (customer bleed); neither returns to the cycle.

Thermodynamics
--------------
Thermally perfect gases (temperature-dependent c_p; no dissociation): dry air and the
products of complete lean combustion of a C12H23 fuel (the Jet-A/JP-8 surrogate of pyCycle and
NASA CEA). The mixture per kilogram at fuel-air ratio ``f`` is
``c_p = (c_p,air + f c_p,d) / (1 + f)``, with ``c_p,d`` the heat-capacity change of the
reaction per kilogram of fuel (12 CO2 + 11.5 H2O - 17.75 O2); h and the entropy function
``phi = int c_p/T dT`` follow in closed form. Both c_p polynomials (degree 8 in T/1000 K,
200-2200 K) are least-squares fits to the NASA Glenn 9-coefficient polynomials of N2, O2,
Ar, CO2 and H2O (McBride, Zehe & Gordon, NASA TP-2002-211556; the same data as pyCycle's
``janaf`` set); the air fit is within 0.05 % of them, the reaction term within 0.6 % (which
weighs f c_p,d / c_p ~ 6 % in the mixture). Enthalpy and entropy are *sensible* values
relative to 298.15 K and 1 atm; the combustor energy balance carries the fuel's lower heating
value ``LHV`` (JP-8, 43.2 MJ/kg, the fuel-exergy default of T2T-SPEC 8) times a combustion
efficiency. The liquid fuel enters at ``T_fuel`` with the JP-8 properties of
:mod:`~t2t_mdao.components.properties.fluids`, so heat the fuel system puts into the fuel
comes back to the cycle.

Off-design physics (component matching, Mattingly, *Elements of Propulsion*, 2nd ed., ch. 8)
----------------------------------------------------------------------------------------------
* compressors and turbines have constant *polytropic* efficiencies, so
  ``ln(PR) = e (phi(T_out) - phi(T_in)) / R`` exactly for a thermally perfect gas (fan, HPC)
  and ``ln(PR) = (phi(T_in) - phi(T_out)) / (e R)`` (HPT, LPT);
* HPT and LPT nozzle guide vanes are choked: ``W sqrt(Tt) / Pt`` is fixed at the HPT and at
  the LPT entry (their design values). This fixes the engine mass flow and the HPT pressure
  ratio;
* HP and LP shaft power balances with mechanical efficiencies; the HP offtake is taken
  after the losses;
* a constant-area mixer conserving mass, energy and impulse, with the static pressures of
  both inlet streams equal (the Kutta condition that sets the bypass ratio), inlet areas
  fixed at design;
* a convergent nozzle of fixed throat area, choked or not (a smooth blend of the two
  conditions, of width ``nozzle_smoothing`` in log units), velocity coefficient ``Cv``.

Per node, three operating points are solved: maximum thrust (``T4 = T4_max``), idle (HPC
pressure ratio ``hpc_PR_idle``: a minimum HP-spool operating point, the proxy of a real idle
schedule's minimum spool speed, so that bleed and offtake raise the idle fuel flow) and the
delivered point, whose fifth condition ``smax(smin(A, 10 C), 10 B) = 0`` (``A`` thrust
error, ``B = ln(T4/T4_max)``, ``C = ln(PR/PR_idle)``) has as root the requirement clipped
smoothly between idle and maximum: a quasi-steady throttle. A requirement above the maximum
is not hidden: the delivered thrust is the maximum and ``thrust_shortfall`` reports the
difference. Spool dynamics (time constants of 1-5 s) are not modelled: they are far below
the ~100 s collocation segments, which cannot resolve them (docs/numerics.md section 2: model
such fast states as quasi-steady).

Unknowns per point: ``ln`` of the fan-exit, HPC-exit, LPT-exit and combustor-exit total
temperatures and of the bypass ratio, with the residuals HP power, LP power, mixer static
pressures, nozzle flow and the throttle condition; the inner states (HPT exit, static states
at the mixer inlets, mixed-out state, nozzle throat) are bracketed 1-D Newton solves inside
each evaluation from a cold start (robust), or extra unknowns of one 11 x 11 Newton system
from a warm start (fast). All nodes are solved together (vectorized, damped Newton with
per-node backtracking on the points not yet converged); a warm start is the previous
solution plus its first-order change with the inputs, and the maximum/idle points are
reused when only the thrust requirement changed (the usual case in a mission Newton solve).
Option ``limits=False`` skips the maximum and idle points (about three times faster) when
``thrust_max``/``thrust_idle`` are not needed.

Validation (tests/components/propulsion/test_turbofan_pycycle.py): pyCycle 4.4 with CEA
thermochemistry, the same cycle and constant-efficiency/choked-turbine maps: thrust within
1.4 %, TSFC within 0.6 % at sea-level static, M0.8/35 kft and M0.5/20 kft, and the fuel cost
of fan bleed, HPC bleed and HP offtake within 0.3 %.

Derivatives are exact: every quantity is carried with its gradient (forward-mode
differentiation, :class:`Jet`) and the implicit solves are differentiated with the
implicit-function theorem; the code is complex-step safe. A solve that does not converge,
or a state outside the model's range, raises :class:`TurbofanAnalysisError`
(an ``om.AnalysisError``).

Entropy and exergy
------------------
Each stream's entropy is ``s = phi(T, f) - R(f) ln(P / P_std)`` (sensible, pseudo-pure gas:
the entropy of mixing of species and the reaction entropy are not counted, consistent with
taking the fuel's exergy equal to its LHV). The entropy generation of every adiabatic
component is ``sum(W s)_out - sum(W s)_in`` (W/K, >= 0); in the combustor the fuel's chemical
energy enters without entropy. Station stagnation states and mass flows are outputs so that
the exergy analysis can use any dead state; the exhaust flow exergy against the local
ambient is an output too.

Bearing/oil heat: the mechanical losses of both shafts, ``(1 - eta_mech) * turbine power``,
are rejected to the engine oil and from there to the engine PAO loop (T2T-SPEC 4 and 5.1).
``eta_mech`` is set so that this is about 25 kW at the sea-level-static design point.
"""

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import LHV_JP8, P_STD, R_UNIVERSAL
from t2t_mdao.components.properties.fluids import JP8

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


# ------------------------------------------------------------------------------------------
# Cycle parameters: the one place they are defined
# ------------------------------------------------------------------------------------------
def _p(default, units, doc, lo=None, hi=None):
    return field(default=default, metadata={"units": units, "doc": doc, "lo": lo, "hi": hi})


@dataclass(frozen=True)
class TurbofanParameters:
    """Cycle parameters of the generic two-spool mixed-flow turbofan (one engine).

    Defaults describe a 20,000 lbf (88,964 N) sea-level-static engine of the F110/F118
    class with a higher bypass ratio for subsonic cruise: OPR 30, BPR 1.8, T4 1,750 K,
    polytropic efficiencies of Mattingly's technology level 4 (fan 0.89, HPC 0.90, turbines
    0.89/0.90). ``fan_PR`` is not a parameter: the design fan pressure ratio is the one that
    gives the design mixer total-pressure ratio ``mixer_ER``. Every field has units and a
    range (``TurbofanParameters.describe()``); override with
    ``TurbofanParameters.from_mapping({...})`` or a case file's ``[engine]`` table.
    """

    thrust_design: float = _p(88964.0, "N", "rated net thrust per engine at the design point "
                              "(sea-level static, ISA, no bleed or offtake): 20,000 lbf",
                              1e3, 1e6)
    design_T_amb: float = _p(288.15, "K", "ambient temperature of the design point", 200, 330)
    design_P_amb: float = _p(101325.0, "Pa", "ambient pressure of the design point", 1e4, 1.1e5)
    design_mach: float = _p(0.0, None, "flight Mach number of the design point", 0.0, 0.9)
    T4_max: float = _p(1750.0, "K", "maximum combustor-exit (turbine-entry) total temperature; "
                       "the maximum-thrust throttle setting", 1200.0, 2100.0)
    hpc_PR_idle: float = _p(4.0, None, "HPC pressure ratio at idle: flight idle is a minimum "
                            "HP-spool operating point (a proxy for the minimum HP-spool speed "
                            "of a real idle schedule), so that idle fuel flow rises when bleed "
                            "or power is taken", 1.2, 20.0)
    OPR: float = _p(30.0, None, "overall pressure ratio Pt3/Pt2 at the design point", 5.0, 60.0)
    BPR: float = _p(1.8, None, "bypass ratio W13/W25 at the design point", 0.2, 8.0)
    mixer_ER: float = _p(1.05, None, "mixer total-pressure ratio Pt6/Pt16 (core/bypass) at "
                         "design; sets the design fan pressure ratio", 0.8, 1.4)
    mach_mixer_bypass: float = _p(0.45, None, "bypass-stream Mach number at the mixer inlet at "
                                  "design; sets the mixer areas", 0.1, 0.8)
    e_fan: float = _p(0.89, None, "fan polytropic efficiency", 0.5, 1.0)
    e_hpc: float = _p(0.90, None, "HPC polytropic efficiency", 0.5, 1.0)
    e_hpt: float = _p(0.89, None, "HPT polytropic efficiency", 0.5, 1.0)
    e_lpt: float = _p(0.90, None, "LPT polytropic efficiency", 0.5, 1.0)
    inlet_recovery: float = _p(0.99, None, "inlet total-pressure recovery Pt2/Pt0 (subsonic)",
                               0.8, 1.0)
    burner_dPqP: float = _p(0.05, None, "combustor total-pressure loss (Pt3-Pt4)/Pt3", 0.0, 0.2)
    eta_burner: float = _p(0.995, None, "combustion efficiency", 0.8, 1.0)
    LHV: float = _p(LHV_JP8, "J/kg", "fuel lower heating value at 298.15 K (JP-8)", 3e7, 5e7)
    bypass_dPqP: float = _p(0.02, None, "bypass duct total-pressure loss (Pt13-Pt16)/Pt13",
                            0.0, 0.2)
    core_duct_dPqP: float = _p(0.01, None, "LPT-exit duct loss (Pt5-Pt6)/Pt5", 0.0, 0.2)
    tailpipe_dPqP: float = _p(0.01, None, "mixer-to-nozzle loss (Pt6A-Pt7)/Pt6A", 0.0, 0.2)
    nozzle_Cv: float = _p(0.985, None, "nozzle velocity coefficient (actual/ideal jet velocity)",
                          0.8, 1.0)
    eta_mech_hp: float = _p(0.9994, None, "HP-shaft mechanical efficiency (losses go to oil)",
                            0.9, 1.0)
    eta_mech_lp: float = _p(0.9994, None, "LP-shaft mechanical efficiency (losses go to oil)",
                            0.9, 1.0)
    thrust_smoothing: float = _p(50.0, "N", "width of the smooth min/max that clip the thrust "
                                 "requirement between idle and maximum thrust and that give "
                                 "the shortfall and excess", 1.0, 5e3)
    nozzle_smoothing: float = _p(0.005, None, "width (log units) of the smooth switch between "
                                 "the choked and unchoked nozzle", 1e-4, 0.1)
    tsfc_floor: float = _p(10.0, "N", "thrust below which TSFC = W_f F / (F^2 + floor^2) stops "
                           "following W_f / F (keeps it finite at zero thrust)", 1e-3, 1e3)

    @classmethod
    def describe(cls):
        """``{name: {'default', 'units', 'doc', 'lo', 'hi'}}`` of every parameter."""
        return {f.name: dict(default=f.default, **f.metadata) for f in dataclasses.fields(cls)}

    @classmethod
    def from_mapping(cls, mapping=None, where="engine"):
        """Build from a mapping of overrides; unknown names or out-of-range values raise
        ``ValueError`` naming the field and its allowed range."""
        mapping = dict(mapping or {})
        known = {f.name: f for f in dataclasses.fields(cls)}
        values = {}
        for name, value in mapping.items():
            if name not in known:
                raise ValueError(f"{where}.{name} is not an engine parameter; allowed: "
                                 f"{', '.join(known)}")
            meta = known[name].metadata
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise ValueError(f"{where}.{name} = {value!r} must be a finite number")
            if (meta["lo"] is not None and value < meta["lo"]) or \
                    (meta["hi"] is not None and value > meta["hi"]):
                raise ValueError(f"{where}.{name} = {value!r} is out of range; allowed "
                                 f"{meta['lo']:g} <= {name} <= {meta['hi']:g}")
            values[name] = float(value)
        params = cls(**values)
        if params.hpc_PR_idle >= params.OPR / 1.2:
            raise ValueError(f"{where}.hpc_PR_idle = {params.hpc_PR_idle:g} must be well below "
                             f"the design HPC pressure ratio (OPR / fan PR)")
        return params

    def to_dict(self):
        """Plain ``{name: value}`` dict."""
        return dataclasses.asdict(self)


DEFAULT_PARAMETERS = TurbofanParameters()
#: The case file that documents and overrides the engine parameters (``cases/`` of the
#: repository beside ``components/``, or ``t2t_mdao/cases/`` of an installed package).
ENGINE_CASE = Path(__file__).resolve().parents[2] / "cases" / "engine.toml"


def load_engine_parameters(source=None):
    """Engine parameters from a TOML file (its ``[engine]`` table), a mapping, or defaults."""
    if source is None:
        return DEFAULT_PARAMETERS
    if isinstance(source, TurbofanParameters):
        return source
    if isinstance(source, (str, Path)):
        with open(source, "rb") as fh:
            source = tomllib.load(fh).get("engine", {})
    return TurbofanParameters.from_mapping(source)


class TurbofanAnalysisError(om.AnalysisError):
    """The engine model could not be evaluated (no converged or no physical solution)."""


# ------------------------------------------------------------------------------------------
# Forward-mode derivative arithmetic
# ------------------------------------------------------------------------------------------
def _dmul(d, c):
    return None if d is None else d * c


def _dsum(*terms):
    out = None
    for t in terms:
        if t is not None:
            out = t if out is None else out + t
    return out


class Jet:
    """A value array ``v`` (shape ``(n,)``) with its gradient ``d`` (shape ``(nv, n)``).

    ``d is None`` means a constant. Arithmetic propagates the gradient by the chain rule;
    values may be complex (complex step).
    """

    __slots__ = ("v", "d")
    __array_ufunc__ = None  # ndarray (op) Jet defers to Jet

    def __init__(self, v, d=None):
        self.v = v
        self.d = d

    def const(self):
        """The same value without gradient."""
        return Jet(self.v)

    def __add__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v + o.v, _dsum(self.d, o.d))
        return Jet(self.v + o, self.d)

    __radd__ = __add__

    def __sub__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v - o.v, _dsum(self.d, _dmul(o.d, -1.0)))
        return Jet(self.v - o, self.d)

    def __rsub__(self, o):
        return Jet(o - self.v, _dmul(self.d, -1.0))

    def __neg__(self):
        return Jet(-self.v, _dmul(self.d, -1.0))

    def __mul__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v * o.v, _dsum(_dmul(self.d, o.v), _dmul(o.d, self.v)))
        return Jet(self.v * o, _dmul(self.d, o))

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Jet):
            r = 1.0 / o.v
            v = self.v * r
            return Jet(v, _dsum(_dmul(self.d, r), _dmul(o.d, -v * r)))
        return Jet(self.v / o, _dmul(self.d, 1.0 / o))

    def __rtruediv__(self, o):
        v = o / self.v
        return Jet(v, _dmul(self.d, -v / self.v))

    def __pow__(self, p):
        return Jet(self.v ** p, _dmul(self.d, p * self.v ** (p - 1)))


def jexp(x):
    v = np.exp(x.v)
    return Jet(v, _dmul(x.d, v))


def jlog(x):
    return Jet(np.log(x.v), _dmul(x.d, 1.0 / x.v))


def jsqrt(x):
    v = np.sqrt(x.v)
    return Jet(v, _dmul(x.d, 0.5 / v))


def hyperbolic_min(a, b, eps):
    """``(a + b - sqrt((a - b)**2 + eps**2)) / 2``: below min(a, b) by at most eps/2."""
    return 0.5 * (a + b - jsqrt((a - b) * (a - b) + eps * eps))


def hyperbolic_max(a, b, eps):
    """``(a + b + sqrt((a - b)**2 + eps**2)) / 2``: above max(a, b) by at most eps/2."""
    return 0.5 * (a + b + jsqrt((a - b) * (a - b) + eps * eps))


def _re(x):
    return np.real(x.v if isinstance(x, Jet) else x)


# ------------------------------------------------------------------------------------------
# Gas properties
# ------------------------------------------------------------------------------------------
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


# ------------------------------------------------------------------------------------------
# 1-D solves with implicit-function-theorem gradients
# ------------------------------------------------------------------------------------------
def _solve_1d(resid, x0, lo, hi, increasing, params, tol=1e-12, maxiter=60):
    """Root of ``resid(x, *params)`` (Jets) in ``[lo, hi]`` per node, with its gradient.

    Bracketed Newton on the values (the bracket uses real parts; bisection where Newton
    leaves it), two plain Newton steps to carry complex-step perturbations, then the
    gradient ``dx = -(dr/dparams) / (dr/dx)`` (implicit-function theorem). ``resid`` must
    be monotone in ``x`` on the bracket. Returns ``(x Jet, converged mask)``.
    """
    pv = [p.const() if isinstance(p, Jet) else p for p in params]
    cplx = any(isinstance(p, Jet) and np.iscomplexobj(p.v) for p in params)
    lo = np.array(np.real(lo), dtype=float)
    hi = np.array(np.real(hi), dtype=float)
    x = np.array(x0, dtype=complex if cplx else float)
    if x.shape != lo.shape:
        x = np.broadcast_to(x, lo.shape).copy()
    one = np.ones((1,) + x.shape)
    xr = np.real(x)
    x = np.where((xr <= lo) | (xr >= hi) | ~np.isfinite(xr), 0.5 * (lo + hi), x)
    ok = np.zeros(x.shape, dtype=bool)
    with np.errstate(all="ignore"):
        for _ in range(maxiter):
            r = resid(Jet(x, one), *pv)
            rr = np.real(r.v)
            step = -r.v / r.d[0]
            xr = np.real(x)
            ok = np.abs(np.real(step)) <= tol * np.abs(xr)
            up = (rr < 0) if increasing else (rr > 0)  # the root lies above x
            lo = np.where(up, np.maximum(lo, xr), lo)
            hi = np.where(up, hi, np.minimum(hi, xr))
            xn = x + step
            xnr = np.real(xn)
            out = ((xnr < lo) | (xnr > hi) | ~np.isfinite(xnr)) & ~ok
            x = np.where(out, 0.5 * (lo + hi), xn)
            if ok.all():
                break
        if cplx:  # bisection steps drop the imaginary part: restore it by Newton steps
            for _ in range(2):
                r = resid(Jet(x, one), *pv)
                x = x - r.v / r.d[0]
            r = resid(Jet(x, one), *pv)
    rx = r.d[0]
    ok = ok & np.isfinite(np.real(x))
    if all(not isinstance(p, Jet) or p.d is None for p in params):
        return Jet(x), ok
    rj = resid(Jet(x), *params)
    return Jet(x, _dmul(rj.d, -1.0 / rx)), ok


def _T_from_h(h_target, f, guess):
    """Temperature at which the gas has sensible enthalpy ``h_target`` (Jet)."""
    def r(T, h, ff):
        return Gas(T, ff).h - h
    shape = np.shape(h_target.v)
    return _solve_1d(r, guess, np.full(shape, T_MIN_GAS), np.full(shape, T_MAX_GAS), True,
                     (h_target, f))


def _T_from_phi(phi_target, f, guess):
    """Temperature at which the entropy function equals ``phi_target`` (Jet)."""
    def r(T, ph, ff):
        return Gas(T, ff).phi - ph
    shape = np.shape(phi_target.v)
    return _solve_1d(r, guess, np.full(shape, T_MIN_GAS), np.full(shape, T_MAX_GAS), True,
                     (phi_target, f))


def _T_from_mach(Tt, gt, f, M):
    """Static temperature at Mach number M (design-point sizing)."""
    def r(T, ht, ff):
        g = Gas(T, ff)
        return 2.0 * (ht - g.h) - M * M * g.cp * g.R * T / (g.cp - g.R)
    return _solve_1d(r, Tt.v / (1 + 0.2 * M * M), 0.5 * _re(Tt), _re(Tt), False, (gt.h, f))


def _sonic_estimate(Tt, gt):
    """Upper estimate of the sonic static temperature, 2 Tt / (gamma(Tt) + 1).

    c_p grows with T, so gamma at the (lower) sonic temperature is larger than at Tt and the
    true sonic temperature lies below this estimate: above it the flow is subsonic.
    """
    cp, R = _re(gt.cp), _re(gt.R)
    return _re(Tt) * 2.0 / (cp / (cp - R) + 1.0)


# Residuals of the inner states: each is monotone in its unknown on its bracket, solved by
# :func:`_solve_1d` from a cold start, or appended to the outer Newton system when warm.
_H_SCALE = 3.0e5     # J/kg
_V_SCALE = 1.0e3     # m/s


def _r_h(T, h, f):
    """Enthalpy inversion: (h(T) - h) / 3e5 (increasing)."""
    return (Gas(T, f).h - h) * (1.0 / _H_SCALE)


def _r_hpt(T, phi4, f, lnT4, R4, e_hpt, ln_g):
    """HPT exit with both NGVs choked: ln(Pt4/Pt45) polytropic = ln(G45/G4) + ln(T4/T45)/2
    (decreasing)."""
    g = Gas(T, f)
    return (phi4 - g.phi) / (e_hpt * R4) - ln_g - 0.5 * (lnT4 - jlog(T))


def _r_flux(T, ht, phit, f, lnq):
    """Subsonic static state carrying the mass flux q = W/(Pt A): ln(P V/(R T Pt)) - ln q
    (decreasing between the sonic point and Tt)."""
    g = Gas(T, f)
    return -(phit - g.phi) / g.R + 0.5 * jlog(2.0 * (ht - g.h)) - jlog(g.R * T) - lnq


def _r_impulse(T, ht, f, i_w):
    """Mixed-out state of a constant-area mixer: (R T/V + V - impulse/W)/1e3 (increasing
    between the sonic point and Tt; continuity and momentum with P = W R T/(V A))."""
    g = Gas(T, f)
    V = jsqrt(2.0 * (ht - g.h))
    return (g.R * T / V + V - i_w) * (1.0 / _V_SCALE)


def _r_throat(T, ht, phit, f, lnpr, eps):
    """Convergent-nozzle throat: smin(-ln M, ln(P/P0)) (both increasing with T): Mach 1 when
    the pressure ratio is supercritical, P = P0 otherwise, blended over eps."""
    g = Gas(T, f)
    a = 0.5 * jlog(g.cp * g.R * T / ((g.cp - g.R) * 2.0 * (ht - g.h)))
    b = lnpr - (phit - g.phi) / g.R
    return hyperbolic_min(a, b, eps)


#: Inner states, in the order of the outer unknowns 5.. of the warm (flat) Newton system.
INNER = ("T45", "T6s", "T16s", "Tt6A", "T6As", "T8")
_NX5 = 5
_NXF = _NX5 + len(INNER)


class _Inner:
    """Provides the inner states: solved in place (``x`` of length 5, cold start) or taken
    from the unknowns with their residual recorded (``x`` of length 11, warm start)."""

    def __init__(self, x, ctx):
        self.flat = len(x) == _NXF
        self.x, self.ctx = x, ctx
        self.res = {}

    def get(self, name, resid, params, guess, lo, hi, increasing):
        if not self.flat:
            T, ok = _solve_1d(resid, self.ctx.get(name, guess), lo, hi, increasing, params)
            self.ctx[name] = np.real(T.v)
            return T, ok
        T = jexp(self.x[_NX5 + INNER.index(name)])
        self.res[name] = resid(T, *params)
        Tr = np.real(T.v)
        return T, (Tr > lo) & (Tr < hi)

    def residuals(self):
        return [self.res[k] for k in INNER] if self.flat else []


def _static_from_flux(inner, name, Tt, gt, Pt, flux, f, guess):
    """Subsonic static temperature at which the mass flux P V/(R T) equals ``flux``.
    Infeasible where even the (near-)sonic flux is too small."""
    lnq = jlog(flux / Pt)
    lo = _sonic_estimate(Tt, gt)
    hi = _re(Tt) * (1.0 - 1e-9)
    fc = None if f is None else f.const()
    r_lo = _r_flux(Jet(lo + 0.0 * Tt.v), gt.h.const(), gt.phi.const(), fc, lnq.const())
    T, ok = inner.get(name, _r_flux, (gt.h, gt.phi, f, lnq), guess, lo, hi, False)
    return T, ok & (np.real(r_lo.v) > 0)


def _mixed_out(inner, Tt, gt, f, W, impulse, area, guess):
    """Subsonic mixed-out static state and total pressure of the constant-area mixer.
    Returns ``(T, gas, V, Pt, feasible)``."""
    i_w = impulse / W
    lo = _sonic_estimate(Tt, gt)
    hi = _re(Tt) * (1.0 - 1e-9)
    fc = None if f is None else f.const()
    r_lo = _r_impulse(Jet(lo + 0.0 * Tt.v), gt.h.const(), fc, i_w.const())
    T, ok = inner.get("T6As", _r_impulse, (gt.h, f, i_w), guess, lo, hi, True)
    g = Gas(T, f)
    V = jsqrt(2.0 * (gt.h - g.h))
    Pt = W * g.R * T / (V * area) * jexp((gt.phi - g.phi) / g.R)
    return T, g, V, Pt, ok & (np.real(r_lo.v) < 0)


def _throat(inner, Tt, gt, Pt, f, P0, eps, guess):
    """Static state at the throat of the convergent nozzle, choked or expanded to ambient.
    Returns ``(T, gas, P, V, feasible)``; infeasible where Pt <= P0 (no forward flow)."""
    lnpr = jlog(Pt / P0)
    lo = 0.6 * _re(Tt)
    hi = _re(Tt) * (1.0 - 1e-9)
    T, ok = inner.get("T8", _r_throat, (gt.h, gt.phi, f, lnpr, eps), guess, lo, hi, True)
    g = Gas(T, f)
    P = Pt * jexp(-(gt.phi - g.phi) / g.R)
    V = jsqrt(2.0 * (gt.h - g.h))
    return T, g, P, V, ok & (np.real(lnpr.v) > 1e-6)


def _burner_far(g3, T4, h_fuel, p):
    """Fuel-air ratio that heats air from the HPC exit to T4 (energy balance, sensible h).

    ``h_air(T3) + f (eta_b LHV + h_fuel) = h_air(T4) + f h_d(T4)``.
    """
    a = _gas_arrays(T4.v)
    ha4 = Jet(a[2], _dmul(T4.d, a[0]))
    hd4 = Jet(a[3], _dmul(T4.d, a[1]))
    return (ha4 - g3.h) / (p.eta_burner * p.LHV + h_fuel - hd4)


def _entropy(g, P):
    """Sensible entropy ``phi - R ln(P / P_std)`` of a gas state, J/(kg K)."""
    return g.phi - g.R * jlog(P / P_STD)


# ------------------------------------------------------------------------------------------
# Freestream and the cycle
# ------------------------------------------------------------------------------------------
def _freestream(u, p, ctx):
    """Freestream stagnation state and fan-face state from ambient T, P and Mach."""
    T0, P0, M0 = u["T_amb"], u["P_amb"], u["mach"]
    g0 = Gas(T0)
    V0 = M0 * jsqrt(g0.gamma() * g0.R * T0)
    shape = np.shape(T0.v)
    Tt0, ok = _solve_1d(_r_h, ctx.get("Tt0", _re(T0) * (1.0 + 0.2 * _re(M0) ** 2)),
                        np.full(shape, T_MIN_GAS), np.full(shape, T_MAX_GAS), True,
                        (g0.h + 0.5 * V0 * V0, None))
    ctx["Tt0"] = np.real(Tt0.v)
    g2 = Gas(Tt0)
    Pt0 = P0 * jexp((g2.phi - g0.phi) / g0.R)
    Pt2 = Pt0 * p.inlet_recovery
    Tf = u["T_fuel"]
    h_f, cp_f = JP8().enthalpy(Tf.v)
    s_f, ds_f, _ = JP8().entropy(Tf.v)
    return dict(T0=T0, P0=P0, V0=V0, g0=g0, Tt0=Tt0, g2=g2, Pt0=Pt0, Pt2=Pt2,
                h_fuel=Jet(h_f, _dmul(Tf.d, cp_f)), s_fuel=Jet(s_f, _dmul(Tf.d, ds_f)), ok=ok)


def _cycle(x, fs, u, p, dz, ctx, outputs=False):
    """Matching residuals (and, optionally, every output) at the unknowns ``x``.

    ``x``: Jets ``ln`` of (Tt13, Tt3, Tt5, BPR, T4) and, for the warm (flat) system, of the
    inner states :data:`INNER`. Returns ``(residuals (4, + 6 if flat), key quantities,
    outputs or None, feasible mask)``.
    """
    inner = _Inner(x, ctx)
    g2, Pt2, Tt2 = fs["g2"], fs["Pt2"], fs["Tt0"]
    T13 = jexp(x[0])
    T3 = jexp(x[1])
    T5 = jexp(x[2])
    bpr = jexp(x[3])
    T4 = jexp(x[4])
    g13, g3 = Gas(T13), Gas(T3)
    ln_fan = p.e_fan * (g13.phi - g2.phi) / R_AIR_TF
    ln_hpc = p.e_hpc * (g3.phi - g13.phi) / R_AIR_TF
    Pt13 = Pt2 * jexp(ln_fan)
    Pt3 = Pt13 * jexp(ln_hpc)
    far = _burner_far(g3, T4, fs["h_fuel"], p)
    g4 = Gas(T4, far)
    R4 = g4.R
    Pt4 = Pt3 * (1.0 - p.burner_dPqP)
    W4 = dz.Gamma4 * Pt4 / jsqrt(T4)
    W31 = W4 / (1.0 + far)
    Wf = W31 * far
    W25 = W31 + u["W_bleed_hpc"]
    W13 = bpr * W25
    W2 = W25 + W13
    W16 = W13 - u["W_bleed_fan"]
    ok = np.real(W16.v) > 0
    # HPT exit: both nozzle guide vanes choked
    T4r = _re(T4)
    T45, ok45 = inner.get("T45", _r_hpt, (g4.phi, far, x[4], R4, p.e_hpt,
                                          math.log(dz.Gamma45 / dz.Gamma4)),
                          T4r * dz.stations["Tt45"] / p.T4_max, 0.3 * T4r, T4r, False)
    g45, g5 = Gas(T45, far), Gas(T5, far)
    Pt45 = Pt4 * jexp(-(g4.phi - g45.phi) / (p.e_hpt * R4))
    Pt5 = Pt45 * jexp(-(g45.phi - g5.phi) / (p.e_lpt * R4))
    P_hpt = W4 * (g4.h - g45.h)
    P_lpt = W4 * (g45.h - g5.h)
    scale = 1004.0 * Tt2
    r_hp = (p.eta_mech_hp * P_hpt - W25 * (g3.h - g13.h) - u["P_offtake"]) / (W25 * scale)
    r_lp = (p.eta_mech_lp * P_lpt - W2 * (g13.h - g2.h)) / (W2 * scale)
    # mixer inlets: subsonic statics in the fixed design areas, equal static pressures
    Pt6 = Pt5 * (1.0 - p.core_duct_dPqP)
    Pt16 = Pt13 * (1.0 - p.bypass_dPqP)
    T6s, ok6 = _static_from_flux(inner, "T6s", T5, g5, Pt6, W4 / dz.A6, far, 0.96 * _re(T5))
    T16s, ok16 = _static_from_flux(inner, "T16s", T13, g13, Pt16, W16 / dz.A16, None,
                                   0.96 * _re(T13))
    g6s, g16s = Gas(T6s, far), Gas(T16s)
    ln_P6 = jlog(Pt6) - (g5.phi - g6s.phi) / R4
    ln_P16 = jlog(Pt16) - (g13.phi - g16s.phi) / R_AIR_TF
    r_mix = ln_P6 - ln_P16
    V6 = jsqrt(2.0 * (g5.h - g6s.h))
    V16 = jsqrt(2.0 * (g13.h - g16s.h))
    P6s, P16s = jexp(ln_P6), jexp(ln_P16)
    # mixed-out state: mass, energy, impulse
    W6A = W4 + W16
    far6A = Wf / (W31 + W16)
    h6A = (W4 * g5.h + W16 * g13.h) / W6A
    Tt6A, ok6A = inner.get("Tt6A", _r_h, (h6A, far6A), 0.5 * (_re(T5) + _re(T13)),
                           T_MIN_GAS + 0.0 * T4r, T_MAX_GAS + 0.0 * T4r, True)
    g6A = Gas(Tt6A, far6A)
    impulse = P6s * dz.A6 + W4 * V6 + P16s * dz.A16 + W16 * V16
    T6As, g6As, V6A, Pt6A, okm = _mixed_out(inner, Tt6A, g6A, far6A, W6A, impulse,
                                            dz.A6 + dz.A16, 0.96 * _re(Tt6A))
    # nozzle
    Pt7 = Pt6A * (1.0 - p.tailpipe_dPqP)
    T8, g8, P8, V8, ok8 = _throat(inner, Tt6A, g6A, Pt7, far6A, fs["P0"], p.nozzle_smoothing,
                                  0.86 * _re(Tt6A))
    ln_W8 = jlog(P8 * V8 * dz.A8 / (g8.R * T8))
    r_noz = ln_W8 - jlog(W6A)
    Fg = p.nozzle_Cv * W6A * V8 + (P8 - fs["P0"]) * dz.A8
    Fn = Fg - W2 * fs["V0"]
    ok = ok & ok45 & ok6 & ok16 & ok6A & okm & ok8 & fs["ok"]
    res = [r_hp, r_lp, r_mix, r_noz] + inner.residuals()
    key = {"Fn": Fn, "ln_hpc": ln_hpc}
    if not outputs:
        return res, key, None, ok
    # ---- outputs: states, entropy generation, exergy, heat ------------------------------
    s0 = _entropy(fs["g0"], fs["P0"])
    s2 = _entropy(g2, Pt2)
    s13 = _entropy(g13, Pt13)
    s16 = _entropy(g13, Pt16)
    s3 = _entropy(g3, Pt3)
    s4 = _entropy(g4, Pt4)
    s45 = _entropy(g45, Pt45)
    s5 = _entropy(g5, Pt5)
    s6A = _entropy(g6A, Pt6A)
    # nozzle velocity loss: kinetic energy (1 - Cv^2) V^2/2 dissipated at the jet temperature
    ds_cv = (1.0 - p.nozzle_Cv ** 2) * 0.5 * V8 * V8 / T8
    s9 = _entropy(g6A, Pt7) + ds_cv
    Pt9 = Pt7 * jexp(-ds_cv / g6A.R)
    out = {
        "fuel_flow": Wf, "T4": T4, "FAR": far, "BPR": bpr,
        "OPR": Pt3 / Pt2, "fan_PR": jexp(ln_fan), "hpc_PR": jexp(ln_hpc),
        "W_air": W2, "W_core": W25, "W_bypass": W16, "W_exhaust": W6A,
        "FAR_exhaust": far6A,
        "Tt2": Tt2, "Pt2": Pt2, "Tt13": T13, "Pt13": Pt13, "Tt16": T13, "Pt16": Pt16,
        "Tt3": T3, "Pt3": Pt3, "Pt4": Pt4, "Tt45": T45, "Pt45": Pt45, "Tt5": T5, "Pt5": Pt5,
        "Tt6A": Tt6A, "Pt6A": Pt6A,
        "T9": T8, "P9": P8, "V9": p.nozzle_Cv * V8, "Pt9": Pt9,
        "HPT_power": P_hpt, "LPT_power": P_lpt,
        "oil_heat": (1.0 - p.eta_mech_hp) * P_hpt + (1.0 - p.eta_mech_lp) * P_lpt,
        "S_gen_inlet": W2 * (s2 - s0),
        "S_gen_fan": W2 * (s13 - s2),
        "S_gen_hpc": W25 * (s3 - s13),
        "S_gen_combustor": W4 * s4 - W31 * s3 - Wf * fs["s_fuel"],
        "S_gen_hpt": W4 * (s45 - s4),
        "S_gen_lpt": W4 * (s5 - s45),
        "S_gen_bypass_duct": W16 * (s16 - s13),
        "S_gen_mixer": W6A * s6A - W4 * s5 - W16 * s16,
        "S_gen_nozzle": W6A * (s9 - s6A),
    }
    total = None
    for k in list(out):
        if k.startswith("S_gen_"):
            total = out[k] if total is None else total + out[k]
    out["S_gen_total"] = total
    # exhaust flow exergy against the local ambient (thermo-mechanical, pseudo-pure gas)
    ga = Gas(fs["T0"], far6A)
    out["exhaust_exergy"] = W6A * ((g6A.h - ga.h) - fs["T0"] * (s9 - _entropy(ga, fs["P0"])))
    return res, key, out, ok


# ------------------------------------------------------------------------------------------
# Design point
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TurbofanDesign:
    """The sized engine: fixed geometry and the design-point cycle.

    ``Gamma4``, ``Gamma45``: HPT and LPT entry flow capacities ``W sqrt(Tt)/Pt``
    (kg K^0.5/(s Pa)); ``A6``, ``A16``, ``A8``: core and bypass mixer-inlet areas and nozzle
    throat area (m**2); ``fan_PR``, ``hpc_PR``; ``W2`` design air flow (kg/s); ``fuel_flow``
    (kg/s), ``tsfc`` (kg/(N s)); ``x`` the design values of the off-design unknowns;
    ``stations`` the design station states (SI).
    """

    params: TurbofanParameters
    W2: float
    fan_PR: float
    hpc_PR: float
    Gamma4: float
    Gamma45: float
    A6: float
    A16: float
    A8: float
    fuel_flow: float
    tsfc: float
    mixer_ER: float
    x: tuple
    stations: dict


def _design_cycle(p, fan_PR, full):
    one = lambda v: Jet(np.atleast_1d(np.asarray(v, dtype=float)))  # noqa: E731
    u = dict(T_amb=one(p.design_T_amb), P_amb=one(p.design_P_amb),
             mach=one(p.design_mach), T_fuel=one(T_REF))
    fs = _freestream(u, p, {})
    g2, Pt2 = fs["g2"], fs["Pt2"]
    T13, _ = _T_from_phi(g2.phi + R_AIR_TF * math.log(fan_PR) / p.e_fan, None,
                         1.3 * fs["Tt0"].v)
    g13 = Gas(T13)
    hpc_PR = p.OPR / fan_PR
    T3, _ = _T_from_phi(g13.phi + R_AIR_TF * math.log(hpc_PR) / p.e_hpc, None, 2.0 * T13.v)
    g3 = Gas(T3)
    T4 = one(p.T4_max)
    far = _burner_far(g3, T4, fs["h_fuel"], p)
    g4 = Gas(T4, far)
    W25 = 1.0  # per kg/s of core air; scaled to the rated thrust below
    W4 = W25 * (1.0 + far)
    W2 = W25 * (1.0 + p.BPR)
    T45, _ = _T_from_h(g4.h - W25 * (g3.h - g13.h) / (p.eta_mech_hp * W4), far, 0.8 * T4.v)
    g45 = Gas(T45, far)
    T5, _ = _T_from_h(g45.h - W2 * (g13.h - g2.h) / (p.eta_mech_lp * W4), far, 0.8 * T45.v)
    g5 = Gas(T5, far)
    Pt13 = Pt2 * fan_PR
    Pt3 = Pt13 * hpc_PR
    Pt4 = Pt3 * (1.0 - p.burner_dPqP)
    Pt45 = Pt4 * jexp(-(g4.phi - g45.phi) / (p.e_hpt * g4.R))
    Pt5 = Pt45 * jexp(-(g45.phi - g5.phi) / (p.e_lpt * g4.R))
    Pt6 = Pt5 * (1.0 - p.core_duct_dPqP)
    Pt16 = Pt13 * (1.0 - p.bypass_dPqP)
    ER = float((Pt6 / Pt16).v[0])
    if not full:
        return ER
    # mixer: bypass static from the design Mach number, core static pressure matched to it
    W16 = p.BPR * W25
    T16s, _ = _T_from_mach(T13, g13, None, p.mach_mixer_bypass)
    g16s = Gas(T16s)
    P16s = Pt16 * jexp(-(g13.phi - g16s.phi) / R_AIR_TF)
    V16 = jsqrt(2.0 * (g13.h - g16s.h))
    A16 = W16 * R_AIR_TF * T16s / (P16s * V16)
    T6s, _ = _T_from_phi(g5.phi - g4.R * jlog(Pt6 / P16s), far, 0.97 * T5.v)
    g6s = Gas(T6s, far)
    V6 = jsqrt(2.0 * (g5.h - g6s.h))
    A6 = W4 * g4.R * T6s / (P16s * V6)
    W6A = W4 + W16
    far6A = far * W25 / (W25 + W16)
    Tt6A, _ = _T_from_h((W4 * g5.h + W16 * g13.h) / W6A, far6A, 0.5 * (T5.v + T13.v))
    g6A = Gas(Tt6A, far6A)
    impulse = P16s * (A6 + A16) + W4 * V6 + W16 * V16
    T6As, _, _, Pt6A, okm = _mixed_out(_Inner((), {}), Tt6A, g6A, far6A, W6A, impulse, A6 + A16,
                                       0.97 * Tt6A.v)
    Pt7 = Pt6A * (1.0 - p.tailpipe_dPqP)
    T8, g8, P8, V8, ok8 = _throat(_Inner((), {}), Tt6A, g6A, Pt7, far6A, fs["P0"],
                                  p.nozzle_smoothing, 0.86 * Tt6A.v)
    if not (okm.all() and ok8.all()):
        raise ValueError("engine design point: mixer or nozzle has no subsonic solution")
    A8 = W6A * g8.R * T8 / (P8 * V8)
    Fn = p.nozzle_Cv * W6A * V8 + (P8 - fs["P0"]) * A8 - W2 * fs["V0"]
    k = p.thrust_design / float(np.real(Fn.v[0]))  # kg/s of core air for the rated thrust
    v = lambda j: float(np.real(np.atleast_1d(j.v if isinstance(j, Jet) else j)[0]))  # noqa
    st = {"Tt2": v(fs["Tt0"]), "Pt2": v(Pt2), "Tt13": v(T13), "Pt13": v(Pt13),
          "Tt3": v(T3), "Pt3": v(Pt3), "Tt4": p.T4_max, "Pt4": v(Pt4), "Tt45": v(T45),
          "Pt45": v(Pt45), "Tt5": v(T5), "Pt5": v(Pt5), "Tt6A": v(Tt6A), "Pt6A": v(Pt6A),
          "T8": v(T8), "P8": v(P8), "V8": v(V8), "FAR": v(far), "W25": k,
          "W2": v(W2) * k, "HPT_power": v(W4 * (g4.h - g45.h)) * k,
          "LPT_power": v(W4 * (g45.h - g5.h)) * k, "mixer_T6s": v(T6s),
          "mixer_T16s": v(T16s), "M6": v(V6) / math.sqrt(v(g6s.gamma() * g6s.R * T6s))}
    return TurbofanDesign(
        params=p, W2=v(W2) * k, fan_PR=fan_PR, hpc_PR=hpc_PR,
        Gamma4=v(W4 * jsqrt(T4) / Pt4) * k, Gamma45=v(W4 * jsqrt(T45) / Pt45) * k,
        A6=v(A6) * k, A16=v(A16) * k, A8=v(A8) * k, fuel_flow=v(far) * k,
        tsfc=v(far) * k / p.thrust_design, mixer_ER=ER,
        x=(math.log(v(T13)), math.log(v(T3)), math.log(v(T5)), math.log(p.BPR)), stations=st)


def design_isentropic_efficiencies(design):
    """Isentropic (adiabatic) efficiencies equivalent to the polytropic ones at the design
    point: ``{'fan', 'hpc', 'hpt', 'lpt'}`` (for peer tools such as pyCycle and reports)."""
    s = design.stations

    def gas(T, f=None):
        return Gas(Jet(np.atleast_1d(float(T))), None if f is None else Jet(np.atleast_1d(f)))

    def T_ideal(g_in, f, ln_pr):
        T, _ = _T_from_phi(g_in.phi + g_in.R * ln_pr, None if f is None else Jet(np.atleast_1d(f)),
                           g_in.T.v)
        return gas(float(np.real(T.v[0])), f)

    def comp(T_in, T_out, pr):
        gi, go = gas(T_in), gas(T_out)
        return float(((T_ideal(gi, None, math.log(pr)).h - gi.h) / (go.h - gi.h)).v[0])

    def turb(T_in, T_out, pr, f):
        gi, go = gas(T_in, f), gas(T_out, f)
        return float(((gi.h - go.h) / (gi.h - T_ideal(gi, f, -math.log(pr)).h)).v[0])

    f = s["FAR"]
    return {"fan": comp(s["Tt2"], s["Tt13"], design.fan_PR),
            "hpc": comp(s["Tt13"], s["Tt3"], design.hpc_PR),
            "hpt": turb(s["Tt4"], s["Tt45"], s["Pt4"] / s["Pt45"], f),
            "lpt": turb(s["Tt45"], s["Tt5"], s["Pt45"] / s["Pt5"], f)}


@lru_cache(maxsize=32)
def design_turbofan(params=DEFAULT_PARAMETERS):
    """Size the engine at its design point (:class:`TurbofanDesign`).

    The fan pressure ratio is found by bisection such that the mixer total-pressure ratio
    Pt6/Pt16 equals ``mixer_ER`` (the LPT, which drives the fan, then leaves the core stream
    at the right pressure to mix); the air flow is then scaled to the rated thrust.
    """
    p = params
    lo, hi = 1.1, min(8.0, p.OPR / 1.5)
    f_lo, f_hi = _design_cycle(p, lo, False) - p.mixer_ER, _design_cycle(p, hi, False) - p.mixer_ER
    if not np.isfinite(f_lo * f_hi) or f_lo * f_hi > 0:
        raise ValueError(f"engine design: no fan pressure ratio in [{lo}, {hi:.3g}] gives "
                         f"mixer_ER = {p.mixer_ER:g}; change BPR, OPR or T4_max")
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        fm = _design_cycle(p, mid, False) - p.mixer_ER
        if (fm > 0) == (f_lo > 0):
            lo, f_lo = mid, fm
        else:
            hi = mid
        if hi - lo < 1e-14:
            break
    return _design_cycle(p, 0.5 * (lo + hi), True)


# ------------------------------------------------------------------------------------------
# Off-design: vectorized matching solves
# ------------------------------------------------------------------------------------------
#: Inputs per node: (name, units, default, description). Flows and power are per engine.
INPUTS = (
    ("T_amb", "K", 288.15, "ambient static temperature"),
    ("P_amb", "Pa", 101325.0, "ambient static pressure"),
    ("mach", None, 0.0, "flight Mach number"),
    ("thrust_req", "N", 40e3, "net thrust required from one engine"),
    ("W_bleed_fan", "kg/s", 0.0,
     "fan (bypass) bleed air extracted at the fan-exit state, per engine"),
    ("W_bleed_hpc", "kg/s", 0.0, "HPC bleed air extracted at the HPC-exit state, per engine"),
    ("P_offtake", "W", 0.0, "HP-shaft power offtake (generator), per engine"),
    ("T_fuel", "K", 298.15, "fuel temperature at the combustor inlet"),
)
INPUT_NAMES = tuple(i[0] for i in INPUTS)
_IREQ = INPUT_NAMES.index("thrust_req")

#: Outputs per node: (name, units, description). Per engine unless the name ends in _total.
OUTPUTS = (
    ("fuel_flow", "kg/s", "fuel flow of one engine"),
    ("thrust", "N", "delivered net thrust of one engine"),
    ("thrust_max", "N", "maximum net thrust available (T4 = T4_max) of one engine"),
    ("thrust_idle", "N", "idle net thrust (HPC pressure ratio = hpc_PR_idle, or maximum thrust "
     "where that would need more than T4_max) of one engine"),
    ("thrust_shortfall", "N", "smooth max(thrust_req - thrust_max, 0) >= 0: requirement the "
     "engine cannot meet"),
    ("thrust_excess", "N", "smooth max(thrust_idle - thrust_req, 0) >= 0: thrust above the "
     "requirement at idle"),
    ("T4", "K", "combustor-exit (turbine-entry) total temperature"),
    ("throttle", None, "(thrust - thrust_idle)/(thrust_max - thrust_idle): 0 idle, 1 maximum"),
    ("TSFC", "kg/(N*s)", "thrust-specific fuel consumption W_f F/(F^2 + tsfc_floor^2)"),
    ("FAR", None, "combustor fuel-air ratio"),
    ("BPR", None, "bypass ratio W13/W25 (bypass flow before the fan bleed)"),
    ("OPR", None, "overall pressure ratio Pt3/Pt2"),
    ("fan_PR", None, "fan pressure ratio Pt13/Pt2"),
    ("hpc_PR", None, "HPC pressure ratio Pt3/Pt13"),
    ("W_air", "kg/s", "engine inlet air flow W2 (includes both bleeds)"),
    ("W_core", "kg/s", "core air flow W25 entering the HPC"),
    ("W_bypass", "kg/s", "bypass air flow W16 reaching the mixer (after the fan bleed)"),
    ("W_exhaust", "kg/s", "nozzle mass flow W9 (air and burned fuel)"),
    ("FAR_exhaust", None, "fuel-air ratio of the mixed exhaust"),
    ("Tt2", "K", "fan-face total temperature"),
    ("Pt2", "Pa", "fan-face total pressure"),
    ("Tt13", "K", "fan-exit total temperature (fan bleed source)"),
    ("Pt13", "Pa", "fan-exit total pressure (fan bleed source)"),
    ("Tt16", "K", "bypass-duct exit total temperature (mixer bypass inlet)"),
    ("Pt16", "Pa", "bypass-duct exit total pressure (mixer bypass inlet)"),
    ("Tt3", "K", "HPC-exit total temperature (HPC bleed source)"),
    ("Pt3", "Pa", "HPC-exit total pressure (HPC bleed source)"),
    ("Pt4", "Pa", "combustor-exit total pressure"),
    ("Tt45", "K", "HPT-exit total temperature"),
    ("Pt45", "Pa", "HPT-exit total pressure"),
    ("Tt5", "K", "LPT-exit total temperature"),
    ("Pt5", "Pa", "LPT-exit total pressure"),
    ("Tt6A", "K", "mixed-out total temperature (= nozzle and exhaust total temperature)"),
    ("Pt6A", "Pa", "mixed-out total pressure"),
    ("T9", "K", "nozzle exit (throat) static temperature"),
    ("P9", "Pa", "nozzle exit (throat) static pressure"),
    ("V9", "m/s", "jet velocity (Cv times the isentropic velocity)"),
    ("Pt9", "Pa", "exhaust total pressure (after tailpipe and velocity losses)"),
    ("HPT_power", "W", "HPT shaft power"),
    ("LPT_power", "W", "LPT shaft power"),
    ("oil_heat", "W", "bearing/oil heat rejected to the engine PAO loop (shaft losses)"),
    ("S_gen_inlet", "W/K", "entropy generation rate, inlet"),
    ("S_gen_fan", "W/K", "entropy generation rate, fan"),
    ("S_gen_hpc", "W/K", "entropy generation rate, HPC"),
    ("S_gen_combustor", "W/K", "entropy generation rate, combustor (fuel exergy = LHV)"),
    ("S_gen_hpt", "W/K", "entropy generation rate, HPT"),
    ("S_gen_lpt", "W/K", "entropy generation rate, LPT"),
    ("S_gen_bypass_duct", "W/K", "entropy generation rate, bypass duct"),
    ("S_gen_mixer", "W/K", "entropy generation rate, mixer (with the LPT-exit duct)"),
    ("S_gen_nozzle", "W/K", "entropy generation rate, tailpipe and nozzle (velocity loss)"),
    ("S_gen_total", "W/K", "sum of the component entropy generation rates"),
    ("exhaust_exergy", "W", "exhaust flow exergy against the local ambient dead state"),
)
OUTPUT_NAMES = tuple(o[0] for o in OUTPUTS)
#: Installed totals: (name, per-engine source).
TOTALS = (("fuel_flow_total", "fuel_flow"), ("thrust_total", "thrust"),
          ("thrust_max_total", "thrust_max"), ("thrust_idle_total", "thrust_idle"),
          ("thrust_shortfall_total", "thrust_shortfall"), ("oil_heat_total", "oil_heat"),
          ("S_gen_installed", "S_gen_total"), ("exhaust_exergy_installed", "exhaust_exergy"))
#: Outputs of the maximum-thrust and idle points (only with ``limits=True``).
LIMIT_OUTPUTS = ("thrust_max", "thrust_idle", "throttle", "thrust_excess")
#: Outputs that do not depend on the thrust requirement.
NO_THRUST_REQ = ("thrust_max", "thrust_idle", "thrust_max_total", "thrust_idle_total")
#: Outputs that depend on some inputs only (others: every input).
DEPENDS = {"Tt2": ("T_amb", "mach"), "Pt2": ("T_amb", "P_amb", "mach")}
_NX = 5


def _check_inputs(u):
    # P_offtake may be negative (shaft power supplied, a motoring starter-generator): the
    # cycle is defined for it, and a Newton iterate of a coupled model may pass there
    checks = (("T_amb", 180.0, 340.0), ("P_amb", 1.0e3, 1.2e5), ("mach", 0.0, 0.95),
              ("W_bleed_fan", 0.0, None), ("W_bleed_hpc", 0.0, None),
              ("P_offtake", -1.0e7, None), ("T_fuel", 220.0, 420.0))
    for name, lo, hi in checks:
        v = np.real(u[name])
        bad = ~np.isfinite(v) | (v < lo) | ((v > hi) if hi is not None else False)
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            rng = f"[{lo:g}, {hi:g}]" if hi is not None else f">= {lo:g}"
            raise TurbofanAnalysisError(
                f"turbofan input {name} = {v[i]:.6g} at node {i} is outside the model's "
                f"range {rng}")
    if not np.all(np.isfinite(np.real(u["thrust_req"]))):
        raise TurbofanAnalysisError("turbofan input thrust_req is not finite")


def _seed_jets(vals, offset, nv):
    out = []
    for i, v in enumerate(vals):
        d = np.zeros((nv,) + v.shape, dtype=v.dtype)
        d[offset + i] = 1.0
        out.append(Jet(v, d))
    return out


class _Batch:
    """Operating points solved together: per point the matching unknowns and a fifth
    condition, ``mode`` 0: T4 = T4_max; 1: HPC PR = hpc_PR_idle; 2: thrust requirement.

    For mode 2 the fifth residual is ``smax(smin(A, 10 C), 10 B)`` with
    ``A = (F - F_req)/F_design``, ``B = ln(T4/T4_max)``, ``C = ln(PR/PR_idle)`` (all rising
    with throttle): its root is the requirement clipped between idle and maximum.
    With 5 unknowns the inner states are solved in place (robust cold start); with 11 they
    are unknowns of the same Newton system (fast warm start).
    """

    def __init__(self, u, mode, p, dz):
        self.u, self.mode, self.p, self.dz = u, mode, p, dz
        self.m = [(mode == k).astype(float) for k in range(3)]
        self.ctx = {}
        self.uj = {k: Jet(v) for k, v in u.items()}
        self.fs = _freestream(self.uj, p, self.ctx)
        self.eps = p.thrust_smoothing / p.thrust_design

    def _fifth(self, x4, key, F_req):
        p = self.p
        B = x4 - math.log(p.T4_max)
        C = key["ln_hpc"] - math.log(p.hpc_PR_idle)
        A = (key["Fn"] - F_req) / p.thrust_design
        # B and C weighted 10x so that, away from the limits, the smooth clip moves the
        # matched thrust by less than eps^2 F_design / (40 |B|) (< 0.05 N at 95 % throttle)
        G = hyperbolic_max(hyperbolic_min(A, 10.0 * C, self.eps), 10.0 * B, self.eps)
        # idle, or the maximum point where holding the idle HPC pressure ratio would need
        # more than T4_max (large offtake at high altitude)
        I = hyperbolic_max(10.0 * C, 10.0 * B, self.eps)
        return self.m[0] * B + self.m[1] * I + self.m[2] * G

    def evaluate(self, x):
        """Residuals (nx, N), Jacobian (N, nx, nx) and feasibility at the unknowns x."""
        nx = x.shape[0]
        xj = _seed_jets(list(x), 0, nx)
        res, key, _, ok = _cycle(xj, self.fs, self.uj, self.p, self.dz, self.ctx)
        res.insert(4, self._fifth(xj[4], key, self.uj["thrust_req"]))
        R = np.array([r.v for r in res])
        J = np.moveaxis(np.array([r.d for r in res]), -1, 0)
        return R, J, ok

    def take(self, idx):
        """The sub-batch of the points ``idx`` (inner-state guesses carried over)."""
        sub = _Batch.__new__(_Batch)
        sub.u = {k: v[idx] for k, v in self.u.items()}
        sub.mode, sub.p, sub.dz, sub.eps = self.mode[idx], self.p, self.dz, self.eps
        sub.m = [m[idx] for m in self.m]
        sub.ctx = {k: v[idx] for k, v in self.ctx.items()}
        sub.uj = {k: Jet(v) for k, v in sub.u.items()}
        sub.fs = _freestream(sub.uj, self.p, sub.ctx)
        return sub

    def final(self, x, outputs=True):
        """Residual and output Jets with gradients over (unknowns, inputs)."""
        nx = x.shape[0]
        nv = nx + len(INPUT_NAMES)
        uj = dict(zip(INPUT_NAMES, _seed_jets([self.u[k] for k in INPUT_NAMES], nx, nv)))
        ctx = dict(self.ctx)
        fs = _freestream(uj, self.p, ctx)
        xj = _seed_jets(list(x), 0, nv)
        res, key, out, ok = _cycle(xj, fs, uj, self.p, self.dz, ctx, outputs=outputs)
        res.insert(4, self._fifth(xj[4], key, uj["thrust_req"]))
        out = out or {}
        out["Fn"] = key["Fn"]
        return res, out, ok

    def flat_x(self, x5):
        """Unknowns of the flat system from a converged cold solve (inner states in ctx)."""
        return np.vstack([x5] + [np.log(self.ctx[k])[None] for k in INNER])


def _newton(batch, x0, tol=1e-10, maxiter=40, step_max=0.4):
    """Damped Newton with per-point backtracking, iterating only on the points not yet
    converged. Returns ``(x, converged mask)``; ``batch.ctx`` is left at the solution."""
    x = np.array(x0, dtype=np.result_type(x0, *batch.u.values(), float))
    n = x.shape[1]
    conv = np.zeros(n, dtype=bool)
    act = np.arange(n)          # points of the working batch b
    b = batch
    xa = x
    R, J, ok = b.evaluate(xa)
    for _ in range(maxiter + 1):
        nrm = np.where(ok, np.sqrt(np.sum(np.abs(R) ** 2, axis=0)), np.inf)
        ca = ok & (np.max(np.abs(R), axis=0) < tol)
        if np.iscomplexobj(xa) and ca.any():
            # one more Newton step carries complex-step perturbations to full accuracy
            with np.errstate(all="ignore"):
                dxc = -np.linalg.solve(J[ca], R[:, ca].T[..., None])[..., 0].T
            xa[:, ca] = xa[:, ca] + np.where(np.isfinite(dxc), dxc, 0.0)
        x[:, act] = xa
        conv[act[ca]] = True
        for k, v in b.ctx.items():  # keep the inner states of converged points
            batch.ctx.setdefault(k, np.array(v if b is batch else np.zeros(n, v.dtype)))
            if b is not batch:
                batch.ctx[k][act] = v
        if ca.all() or _ == maxiter:
            break
        if ca.any():
            keep = np.flatnonzero(~ca)
            act, xa = act[keep], xa[:, keep]
            R, J, ok, nrm = R[:, keep], J[keep], ok[keep], nrm[keep]
            b = b.take(keep)
        with np.errstate(all="ignore"):
            try:
                dx = -np.linalg.solve(J, R.T[..., None])[..., 0].T
            except np.linalg.LinAlgError:
                dx = np.full_like(xa, np.nan)
        finite = np.all(np.isfinite(dx), axis=0) & ok
        dx[:, ~finite] = 0.0
        big = np.max(np.abs(np.real(dx)), axis=0)
        lam = np.where(finite, np.minimum(1.0, step_max / np.maximum(big, 1e-300)), 0.0)
        xt = xa + lam * dx
        for _ls in range(16):
            Rt, Jt, okt = b.evaluate(xt)
            nrm_t = np.where(okt, np.sqrt(np.sum(np.abs(Rt) ** 2, axis=0)), np.inf)
            bad = finite & ~(nrm_t <= (1.0 - 1e-4 * lam) * nrm)
            if not bad.any():
                break
            lam[bad] *= 0.5
            xt[:, bad] = xa[:, bad] + lam[bad] * dx[:, bad]
        stuck = bad | ~finite
        if stuck.all():
            break
        if stuck.any():  # points whose line search failed stay put
            xa = np.where(stuck, xa, xt)
            R, J, ok = b.evaluate(xa)
        else:
            xa, R, J, ok = xt, Rt, Jt, okt
    return x, conv


def _cold_guess(u, mode, dz):
    """Starting point from the design point scaled with the corrected T4 (Mattingly)."""
    s, p = dz.stations, dz.params
    T0, M = np.real(u["T_amb"]), np.real(u["mach"])
    Tt2 = T0 * (1.0 + 0.2 * M ** 2)
    th = p.T4_max / s["Tt2"]
    # idle: the corrected T4 at which the HPC pressure ratio falls to hpc_PR_idle
    tau_c = s["Tt3"] / s["Tt13"]
    tau_idle = p.hpc_PR_idle ** (R_AIR_TF / (p.e_hpc * 1020.0))
    r_idle = (tau_idle - 1.0) / (tau_c - 1.0)
    T4_idle = np.clip(r_idle * th * Tt2, 0.3 * p.T4_max, 0.9 * p.T4_max)
    Pt2 = np.real(u["P_amb"]) * (1.0 + 0.2 * M ** 2) ** 3.5
    F_max = p.thrust_design * Pt2 / s["Pt2"] * (1.0 - 0.35 * M)
    frac = np.clip(np.real(u["thrust_req"]) / F_max, 0.05, 1.0)
    T4 = np.where(mode == 0, p.T4_max, np.where(mode == 1, T4_idle,
                                               T4_idle + frac * (p.T4_max - T4_idle)))
    T4 = np.minimum(T4, p.T4_max)
    r4 = (T4 / Tt2) / th
    T13 = Tt2 * (1.0 + (s["Tt13"] / s["Tt2"] - 1.0) * r4)
    T3 = T13 * (1.0 + (tau_c - 1.0) * r4)
    T5 = T4 * s["Tt5"] / s["Tt4"]
    bpr = p.BPR / np.sqrt(r4)
    return np.log(np.array([T13, T3, T5, bpr, T4]))


def _solve_cold(batch, idx, maxiter, tol):
    """Robust path for the points ``idx``: nested Newton (5 unknowns, inner states solved in
    place) from the design-scaled guess, then the flat system's unknowns."""
    sub = _Batch({k: v[idx] for k, v in batch.u.items()}, batch.mode[idx], batch.p, batch.dz)
    x5, conv = _newton(sub, _cold_guess(sub.u, sub.mode, sub.dz), tol, maxiter)
    if not conv.all():
        # second chance from the maximum-thrust guess (a low-power guess may have no
        # physical cycle when much power or bleed is taken)
        bad = np.flatnonzero(~conv)
        sb = sub.take(bad)
        xb, cb = _newton(sb, _cold_guess(sb.u, np.zeros_like(sb.mode), sb.dz), tol, maxiter)
        x5[:, bad] = xb
        conv[bad] = cb
        for k, v in sb.ctx.items():
            sub.ctx[k][bad] = v
    sub.evaluate(x5)  # refresh the inner states at the solution
    return sub.flat_x(np.real(x5)), conv


def _solve_batch(batch, x_warm, maxiter, tol):
    """Flat Newton from the warm start; points that fail go through the cold path."""
    n = batch.mode.size
    if x_warm is not None and x_warm.shape == (_NXF, n):
        x, conv = _newton(batch, x_warm.astype(np.result_type(x_warm, batch.u["T_amb"])),
                          tol, maxiter)
        if conv.all():
            return x
        x = np.array(x)
        todo = np.flatnonzero(~conv)
    else:
        x = np.zeros((_NXF, n), dtype=np.result_type(batch.u["T_amb"], float))
        todo = np.arange(n)
    xc, convc = _solve_cold(batch, todo, maxiter, tol)
    x[:, todo] = xc
    bad = todo[~convc]
    if bad.size == 0:
        batch.ctx.clear()
        x, conv = _newton(batch, x, tol, maxiter)
        bad = np.flatnonzero(~conv)
    if bad.size:
        i = int(bad[0])
        u = {k: float(np.real(v[i])) for k, v in batch.u.items()}
        what = ("maximum thrust", "idle", "thrust matching")[int(batch.mode[i])]
        raise TurbofanAnalysisError(
            f"turbofan cycle ({what}) did not converge at {bad.size} of {n} points (no "
            f"physical operating point, e.g. more bleed or offtake than the engine can give "
            f"at this flight condition, or a numerical failure); "
            f"first: T_amb={u['T_amb']:.6g} K, P_amb={u['P_amb']:.6g} Pa, "
            f"mach={u['mach']:.4g}, thrust_req={u['thrust_req']:.6g} N, "
            f"W_bleed_fan={u['W_bleed_fan']:.4g} kg/s, W_bleed_hpc={u['W_bleed_hpc']:.4g} kg/s, "
            f"P_offtake={u['P_offtake']:.6g} W, T_fuel={u['T_fuel']:.5g} K")
    return x


def _ift(res, outs, nx, cols=None):
    """Input gradients of outputs from the implicit-function theorem.

    ``res``: residual Jets (gradient rows: nx unknowns, then the inputs); ``outs``: output
    Jets; ``cols``: the points to return (default all). ``dY/du = dY/du|_x - dY/dx
    J_x^-1 dR/du``. Returns ``{name: (n_inputs, n_points)}``.
    """
    Rd = np.array([r.d for r in res])               # (nx, nv, N)
    if cols is not None:
        Rd = Rd[..., cols]
    Jx = np.moveaxis(Rd[:, :nx], -1, 0)             # (N, nx, nx)
    Ju = np.moveaxis(Rd[:, nx:], -1, 0)             # (N, nx, nu)
    S = np.moveaxis(np.linalg.solve(Jx, Ju), 0, -1)  # (nx, nu, N): dx/du = -S
    out = {}
    for k, y in outs.items():
        d = y.d if cols is None else y.d[..., cols]
        out[k] = d[nx:] - np.einsum("xn,xun->un", d[:nx], S)
    return out, S


def evaluate_turbofan(inputs, design=None, derivatives=True, warm=None, maxiter=40, tol=1e-10,
                      limits=True):
    """Evaluate one engine at every node: maximum, idle and delivered operating points.

    Parameters
    ----------
    inputs : dict
        ``{name: array (nn,)}`` for the names of :data:`INPUTS` (missing ones take their
        defaults). Values may be complex (complex step).
    design : TurbofanDesign, optional
        The sized engine (default: ``design_turbofan()``).
    derivatives : bool
        Also return the partial derivatives of every output with respect to every input.
    warm : dict, optional
        State kept between calls (solutions used as starting points, and the maximum/idle
        points, reused when only ``thrust_req`` changed); updated in place.
    limits : bool
        Solve the maximum-thrust and idle points too (outputs ``thrust_max``,
        ``thrust_idle``, ``throttle``, ``thrust_excess``). Without them (about three times
        faster) the delivered point is the same, and ``thrust_shortfall`` is the smooth
        ``max(thrust_req - thrust, 0)`` of width ``thrust_smoothing / 50`` (within 0.5 N of
        zero when the requirement is met).

    Returns
    -------
    values : dict ``{output: (nn,) array}`` (per engine);
    partials : dict ``{output: (n_inputs, nn) array}`` in :data:`INPUT_NAMES` order, or None.

    Raises
    ------
    TurbofanAnalysisError
        Inputs outside the model's range, or a cycle that does not converge.
    """
    dz = design or design_turbofan()
    p = dz.params
    nn = max(int(np.size(np.asarray(v))) for v in inputs.values()) if inputs else 1
    cplx = any(np.iscomplexobj(np.asarray(v)) for v in inputs.values())
    dt = complex if cplx else float
    u = {}
    for name, _, default, _ in INPUTS:
        v = np.asarray(inputs.get(name, default), dtype=dt).reshape(-1)
        u[name] = np.broadcast_to(v, (nn,)).copy()
    _check_inputs(u)
    warm = {} if warm is None else warm
    # The maximum and idle points do not depend on thrust_req: they are reused when nothing
    # else changed (the usual case inside a Newton solve of the mission). Starting points
    # are the previous solution plus its first-order change with the inputs.
    others = [k for k in INPUT_NAMES if k != "thrust_req"]
    wkey = nn if limits else ("delivered", nn)
    prev = warm.get(wkey)
    reuse = (limits and not cplx and prev is not None and (prev["derivs"] or not derivatives)
             and all(np.array_equal(prev["u"][k], u[k]) for k in others))
    blocks = (2,) if reuse or not limits else (0, 1, 2)
    mode = np.repeat(np.array(blocks), nn)
    ub = {k: np.tile(v, len(blocks)) for k, v in u.items()}
    batch = _Batch(ub, mode, p, dz)
    xw = None
    if prev is not None:
        cols = np.concatenate([np.arange(b * nn, (b + 1) * nn) for b in blocks]) if limits \
            else np.arange(nn)
        xw = prev["x"][:, cols]
        if prev["S"] is not None:
            du = np.array([np.tile(np.real(u[k]) - prev["u"][k], len(blocks))
                           for k in INPUT_NAMES])
            xw = xw - np.einsum("xun,un->xn", prev["S"][..., cols], du)
    x = _solve_batch(batch, xw, maxiter, tol)
    # final evaluations with input gradients: thrust only at the limits, everything else
    # at the delivered points
    nb = len(blocks)
    idx_d = np.arange((nb - 1) * nn, nb * nn)
    bd = batch.take(idx_d) if nb > 1 else batch
    res, out, ok = bd.final(x[:, idx_d])
    dY, S_d = _ift(res, out, x.shape[0]) if derivatives else ({}, None)
    if not limits:
        Fmax = Fidle = None
        x_all, S_all = np.real(x), S_d
    elif reuse:
        Fmax, Fidle = prev["Fmax"], prev["Fidle"]
        x_all = np.hstack([prev["x"][:, :2 * nn], np.real(x)])
        S_all = None if S_d is None else np.concatenate([prev["S"][..., :2 * nn], S_d], -1)
    else:
        idx_l = np.arange(2 * nn)
        bl = batch.take(idx_l)
        res_l, out_l, ok_l = bl.final(x[:, idx_l], outputs=False)
        ok = np.concatenate([ok_l, ok])
        dF, S_l = _ift(res_l, out_l, x.shape[0]) if derivatives else ({}, None)
        dF = dF.get("Fn")
        Fmax = Jet(out_l["Fn"].v[:nn], dF[:, :nn] if derivatives else None)
        Fidle = Jet(out_l["Fn"].v[nn:], dF[:, nn:] if derivatives else None)
        x_all = np.real(x)
        S_all = None if S_d is None else np.concatenate([S_l, S_d], -1)
    if not ok.all():
        raise TurbofanAnalysisError("turbofan: the converged state left the model's range")
    if not cplx:
        warm[wkey] = dict(u={k: np.real(u[k]).copy() for k in INPUT_NAMES}, x=x_all.copy(),
                        S=None if S_all is None else np.real(S_all), Fmax=Fmax, Fidle=Fidle,
                        derivs=derivatives)
    res_j = {k: Jet(v.v, dY.get(k)) for k, v in out.items()}
    F = res_j.pop("Fn")
    dreq = None
    if derivatives:
        dreq = np.zeros((len(INPUT_NAMES), nn), dtype=dt)
        dreq[_IREQ] = 1.0
    Freq = Jet(u["thrust_req"], dreq)
    w = p.thrust_smoothing
    Wf = res_j["fuel_flow"]
    zero = 0.0 * F.v
    res_j.update(thrust=F, TSFC=Wf * F / (F * F + p.tsfc_floor ** 2))
    if limits:
        res_j.update(
            thrust_max=Fmax, thrust_idle=Fidle,
            thrust_shortfall=hyperbolic_max(Freq - Fmax, zero, w),
            thrust_excess=hyperbolic_max(Fidle - Freq, zero, w),
            throttle=(F - Fidle) / (Fmax - Fidle))
    else:
        res_j["thrust_shortfall"] = hyperbolic_max(Freq - F, zero, w / 50.0)
    values = {k: np.asarray(v.v) for k, v in res_j.items()}
    if not derivatives:
        return values, None
    return values, {k: v.d for k, v in res_j.items()}


# ------------------------------------------------------------------------------------------
# OpenMDAO component
# ------------------------------------------------------------------------------------------
class Turbofan(om.ExplicitComponent):
    """Propulsion subsystem: the turbofan at every time node (quasi-steady throttle).

    Each node is solved three times (maximum thrust, idle, and the thrust requirement
    clipped smoothly between them) by the vectorized matching solves of
    :func:`evaluate_turbofan`; partials are exact (implicit-function theorem) and computed
    with the values in ``compute`` (``compute_partials`` reuses them).

    Inputs (vector of ``num_nodes``; flows and power per engine)
    ------------------------------------------------------------
    T_amb (K), P_amb (Pa), mach (-): ambient static state and flight Mach number;
    thrust_req (N): net thrust required from one engine;
    W_bleed_fan (kg/s): fan (bypass) bleed, taken at the fan-exit state (Tt13, Pt13);
    W_bleed_hpc (kg/s): HPC bleed, taken at the HPC-exit state (Tt3, Pt3);
    P_offtake (W): HP-shaft power offtake; T_fuel (K): fuel temperature at the combustor.

    Outputs (vector of ``num_nodes``)
    ---------------------------------
    Every name of :data:`OUTPUTS` (per engine: fuel flow, delivered/maximum/idle thrust,
    shortfall and excess, T4 and throttle, TSFC, pressure ratios and flows, station total
    temperatures and pressures 2, 13, 16, 3, 4, 45, 5, 6A, 9, shaft powers, oil heat, entropy
    generation rate of every component, exhaust exergy) and the installed totals of
    :data:`TOTALS` (``n_engines`` times the per-engine value).

    Options
    -------
    num_nodes : int
        Number of time nodes.
    n_engines : int
        Engines installed (4).
    params : TurbofanParameters, dict, str or None
        Cycle parameters: defaults, a mapping of overrides, or a TOML file with an
        ``[engine]`` table.
    maxiter : int
        Newton iterations per matching solve.
    limits : bool
        Also solve the maximum and idle points (True). False skips the outputs
        ``thrust_max``, ``thrust_idle``, ``throttle``, ``thrust_excess`` (and their totals)
        and is about three times faster; ``thrust_shortfall`` then comes from the delivered
        point (see :func:`evaluate_turbofan`).

    Raises
    ------
    TurbofanAnalysisError (om.AnalysisError)
        Inputs outside the model's range, or no converged cycle.
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("n_engines", default=4, types=int, desc="number of engines")
        self.options.declare("params", default=None,
                             types=(TurbofanParameters, dict, str, Path, type(None)),
                             desc="cycle parameters (defaults, overrides or a TOML file)")
        self.options.declare("maxiter", default=40, types=int,
                             desc="Newton iterations per matching solve")
        self.options.declare("limits", default=True, types=bool,
                             desc="also solve the maximum and idle points (outputs thrust_max, "
                                  "thrust_idle, throttle, thrust_excess); False is ~3x faster")

    def setup(self):
        nn = self.options["num_nodes"]
        params = load_engine_parameters(self.options["params"])
        self.design = design_turbofan(params)
        for name, units, default, desc in INPUTS:
            self.add_input(name, val=default * np.ones(nn), units=units, desc=desc)
        ar = np.arange(nn)
        lim = self.options["limits"]
        self._outputs_list = [o for o in OUTPUTS if lim or o[0] not in LIMIT_OUTPUTS]
        self._totals = [t for t in TOTALS if lim or t[1] not in LIMIT_OUTPUTS]
        for name, units, desc in self._outputs_list:
            self.add_output(name, val=np.ones(nn), units=units, desc=desc)
        ne = self.options["n_engines"]
        for name, src in self._totals:
            units = dict((o[0], o[1]) for o in OUTPUTS)[src]
            self.add_output(name, val=np.ones(nn), units=units,
                            desc=f"{src} of the {ne} installed engines")
        self._pairs = []
        of_by_input = {inp: [] for inp in INPUT_NAMES}
        for name in [o[0] for o in self._outputs_list] + [t[0] for t in self._totals]:
            for j, inp in enumerate(INPUT_NAMES):
                if inp == "thrust_req" and name in NO_THRUST_REQ:
                    continue
                if name in DEPENDS and inp not in DEPENDS[name]:
                    continue
                of_by_input[inp].append(name)
                self._pairs.append((name, inp, j))
        # one declaration per input for all the outputs that depend on it (diagonal in the
        # nodes): OpenMDAO checks a sparsity pattern once per call, and the engine of every
        # phase's ODE declares some 400 of them
        for inp, names in of_by_input.items():
            if names:
                self.declare_partials(names, inp, rows=ar, cols=ar)
        self._warm = {}
        self._cache = None

    def _run(self, inputs):
        u = {k: inputs[k] for k in INPUT_NAMES}
        key = tuple(np.asarray(u[k]).tobytes() for k in INPUT_NAMES)
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1], self._cache[2]
        vals, parts = evaluate_turbofan(u, self.design, derivatives=True, warm=self._warm,
                                        maxiter=self.options["maxiter"],
                                        limits=self.options["limits"])
        if not np.iscomplexobj(u["T_amb"]) and not any(np.iscomplexobj(v) for v in u.values()):
            self._cache = (key, vals, parts)
        return vals, parts

    def compute(self, inputs, outputs):
        vals, _ = self._run(inputs)
        ne = self.options["n_engines"]
        for name, _, _ in self._outputs_list:
            outputs[name] = vals[name]
        for name, src in self._totals:
            outputs[name] = ne * vals[src]

    def compute_partials(self, inputs, partials):
        _, parts = self._run(inputs)
        ne = float(self.options["n_engines"])
        src = dict(TOTALS)
        for name, inp, j in self._pairs:
            d = parts[src.get(name, name)][j]
            partials[name, inp] = ne * d if name in src else d
