"""The engine model's per-node inputs and outputs.

:data:`INPUTS` (name, units, default, description) of :func:`evaluate_turbofan` and the
``Turbofan`` component, :data:`OUTPUTS` (name, units, description), the installed totals
:data:`TOTALS`, and the tables that set which outputs exist and depend on which inputs
(:data:`LIMIT_OUTPUTS`, :data:`NO_THRUST_REQ`, :data:`DEPENDS`).

Every input, and the output ``oil_heat``, is a variable the engine shares with the rest of
the mission ODE: its units and description are those of the registry
(:data:`~t2t_mdao.components.variables.SHARED_VARIABLES`).
"""

from t2t_mdao.components.variables import SHARED_VARIABLES


def _shared(name):
    """``(units, description)`` of a shared variable."""
    var = SHARED_VARIABLES[name]
    return var.units, var.desc


#: Inputs per node: (name, units, default, description). Flows and power are per engine;
#: units and descriptions from the registry of shared variables.
INPUTS = tuple((name, _shared(name)[0], default, _shared(name)[1])
               for name, default in (("T_amb", 288.15), ("P_amb", 101325.0), ("mach", 0.0),
                                     ("thrust_req", 40e3), ("W_bleed_fan", 0.0),
                                     ("W_bleed_hpc", 0.0), ("P_offtake", 0.0),
                                     ("T_fuel", 298.15)))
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
    ("oil_heat", *_shared("oil_heat")),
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
