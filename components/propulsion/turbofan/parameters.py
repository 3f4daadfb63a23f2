"""Cycle parameters of the turbofan: the one place they are defined.

:class:`TurbofanParameters` (every field with units, a documented range and a default),
:data:`DEFAULT_PARAMETERS`, the engine case file :data:`ENGINE_CASE` and
:func:`load_engine_parameters`, which reads overrides from a mapping or a TOML file's
``[engine]`` table.
"""

import dataclasses
import tomllib
from dataclasses import dataclass
from pathlib import Path

from t2t_mdao.components.constants import LHV_JP8
from t2t_mdao.components.parameters import check, param
from t2t_mdao.components.parameters import describe as _describe


@dataclass(frozen=True)
class TurbofanParameters:
    """Cycle parameters of the generic two-spool mixed-flow turbofan (one engine).

    Defaults describe a 20,000 lbf (88,964 N) sea-level-static engine of the F110/F118
    class with a higher bypass ratio for subsonic cruise: OPR 30, BPR 1.8, T4 1,750 K,
    polytropic efficiencies of Mattingly's technology level 4 (fan 0.89, HPC 0.90, turbines
    0.89/0.90). ``fan_PR`` is not a parameter: the design fan pressure ratio is the one that
    gives the design mixer total-pressure ratio ``mixer_ER``. Every field has units and a
    range (``t2t_mdao.components.parameters.param``, ``TurbofanParameters.describe()``);
    override with ``TurbofanParameters.from_mapping({...})`` or a case file's ``[engine]``
    table.
    """

    thrust_design: float = param(88964.0, "N", "rated net thrust per engine at the design point "
                                 "(sea-level static, ISA, no bleed or offtake): 20,000 lbf",
                                 1e3, 1e6)
    design_T_amb: float = param(288.15, "K", "ambient temperature of the design point", 200, 330)
    design_P_amb: float = param(101325.0, "Pa", "ambient pressure of the design point", 1e4, 1.1e5)
    design_mach: float = param(0.0, None, "flight Mach number of the design point", 0.0, 0.9)
    T4_max: float = param(1750.0, "K", "maximum combustor-exit (turbine-entry) total temperature; "
                          "the maximum-thrust throttle setting", 1200.0, 2100.0)
    hpc_PR_idle: float = param(4.0, None, "HPC pressure ratio at idle: flight idle is a minimum "
                               "HP-spool operating point (a proxy for the minimum HP-spool speed "
                               "of a real idle schedule), so that idle fuel flow rises when bleed "
                               "or power is taken", 1.2, 20.0)
    OPR: float = param(30.0, None, "overall pressure ratio Pt3/Pt2 at the design point", 5.0, 60.0)
    BPR: float = param(1.8, None, "bypass ratio W13/W25 at the design point", 0.2, 8.0)
    mixer_ER: float = param(1.05, None, "mixer total-pressure ratio Pt6/Pt16 (core/bypass) at "
                            "design; sets the design fan pressure ratio", 0.8, 1.4)
    mach_mixer_bypass: float = param(0.45, None, "bypass-stream Mach number at the mixer inlet at "
                                     "design; sets the mixer areas", 0.1, 0.8)
    e_fan: float = param(0.89, None, "fan polytropic efficiency", 0.5, 1.0)
    e_hpc: float = param(0.90, None, "HPC polytropic efficiency", 0.5, 1.0)
    e_hpt: float = param(0.89, None, "HPT polytropic efficiency", 0.5, 1.0)
    e_lpt: float = param(0.90, None, "LPT polytropic efficiency", 0.5, 1.0)
    inlet_recovery: float = param(0.99, None, "inlet total-pressure recovery Pt2/Pt0 (subsonic)",
                                  0.8, 1.0)
    burner_dPqP: float = param(0.05, None, "combustor total-pressure loss (Pt3-Pt4)/Pt3", 0.0, 0.2)
    eta_burner: float = param(0.995, None, "combustion efficiency", 0.8, 1.0)
    LHV: float = param(LHV_JP8, "J/kg", "fuel lower heating value at 298.15 K (JP-8)", 3e7, 5e7)
    bypass_dPqP: float = param(0.02, None, "bypass duct total-pressure loss (Pt13-Pt16)/Pt13",
                               0.0, 0.2)
    core_duct_dPqP: float = param(0.01, None, "LPT-exit duct loss (Pt5-Pt6)/Pt5", 0.0, 0.2)
    tailpipe_dPqP: float = param(0.01, None, "mixer-to-nozzle loss (Pt6A-Pt7)/Pt6A", 0.0, 0.2)
    nozzle_Cv: float = param(0.985, None, "nozzle velocity coefficient (actual/ideal jet velocity)",
                             0.8, 1.0)
    eta_mech_hp: float = param(0.9994, None, "HP-shaft mechanical efficiency (losses go to oil)",
                               0.9, 1.0)
    eta_mech_lp: float = param(0.9994, None, "LP-shaft mechanical efficiency (losses go to oil)",
                               0.9, 1.0)
    thrust_smoothing: float = param(50.0, "N", "width of the smooth min/max that clip the thrust "
                                    "requirement between idle and maximum thrust and that give "
                                    "the shortfall and excess", 1.0, 5e3)
    nozzle_smoothing: float = param(0.005, None, "width (log units) of the smooth switch between "
                                    "the choked and unchoked nozzle", 1e-4, 0.1)
    tsfc_floor: float = param(10.0, "N", "thrust below which TSFC = W_f F / (F^2 + floor^2) stops "
                              "following W_f / F (keeps it finite at zero thrust)", 1e-3, 1e3)

    @classmethod
    def describe(cls):
        """``{name: {'default', 'units', 'doc', 'lo', 'hi', 'lo_open', 'hi_open'}}`` of every
        parameter (:func:`~t2t_mdao.components.parameters.describe`)."""
        return _describe(cls)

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
            values[name] = float(check(value, known[name], where))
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
ENGINE_CASE = Path(__file__).resolve().parents[3] / "cases" / "engine.toml"


#: Keys of a case file's ``[engine]`` table (as in a mission case).
ENGINE_TABLE_KEYS = ("n_engines", "parameters")


def load_engine_parameters(source=None):
    """Engine parameters from a TOML file (its ``[engine.parameters]`` table, as in a mission
    case), a mapping of overrides, or the defaults."""
    if source is None:
        return DEFAULT_PARAMETERS
    if isinstance(source, TurbofanParameters):
        return source
    if isinstance(source, (str, Path)):
        with open(source, "rb") as fh:
            table = tomllib.load(fh).get("engine", {})
        for key in table:
            if key not in ENGINE_TABLE_KEYS:
                raise ValueError(f"{source}: engine.{key} is not allowed; allowed: "
                                 f"{', '.join(ENGINE_TABLE_KEYS)} (the cycle parameters go in "
                                 f"[engine.parameters])")
        source = table.get("parameters", {})
    return TurbofanParameters.from_mapping(source)
