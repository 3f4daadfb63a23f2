"""Every generic parameter and default of the thermal subsystems (APTMS and FTMS), in one place.

The values are *generic*: the original model's data are not available, so each default is
chosen to be consistent with the heat-exchanger design points of docs/model.md §7.1 (flows,
temperatures and duties) and with ordinary practice, and the reason is written next to it.
A case file overrides any of them with a nested dict, for example::

    params = ThermalParameters.from_dict({"aptms": {"ipp": {"P_load": 2.0e5},
                                                    "aca": {"T_set_after": 298.0}}})

Every field is declared with :func:`~t2t_mdao.components.parameters.param`: its default,
units, a one-line description and its allowed range (the reasons for a default are the
``#:`` comments above it). Unknown names, values of the wrong kind and values outside their
range raise a one-line ``ValueError`` naming the dotted field (and the range); each class's
``validate`` checks what involves more than one field.

Time constants (docs/numerics.md section 2: every state slower than ~5-10 s; anything faster
is algebraic):

==================  ===========================================  ==================
state               time constant with the defaults               formula
==================  ===========================================  ==================
T_lca (PAO res.)    31 s                                          (m c_p + C_m)/(mdot c_p)
T_ftms_pao          13 s                                          same
T_eftms_pao         15 s                                          same
T_cockpit           ~1,100 s (open loop), ~150 s closed loop      C/(mdot c_p)
T_aca               ~330 s (open loop)                            C/(mdot c_p)
N_ipp               ~12-20 s closed loop (effective inertia)      J w / (dP/dw)
T_tank              >1,000 s                                      m c_p/(mdot_rec c_p)
controller xi_*     integral times 25-2,000 s, tracking >= 20 s   Kp/Ki, T_track
==================  ===========================================  ==================

Measured at the test equilibria (eigenvalues of d(rates)/d(states), stand-in exchangers):
APTMS closed-loop modes 22-470 s at 35 kft/M 0.8 and 25-150 s at sea level/M 0.45; FTMS
(tank excluded) 14-50 s. tests/components/thermal/test_aptms.py and test_ftms.py assert
> 10 s.
"""

import dataclasses
from dataclasses import dataclass, fields

from t2t_mdao.components.constants import DEFAULT_RAM_RECOVERY
from t2t_mdao.components.parameters import (
    EFFICIENCY,
    FRACTION,
    NON_NEGATIVE,
    POSITIVE,
    check,
    param,
)


def _override(obj, values, where):
    """Return a copy of dataclass ``obj`` with the (nested) ``values`` applied.

    Each overridden value is checked against its field's declared range
    (:func:`~t2t_mdao.components.parameters.check`), then the new object's ``validate`` (if
    it has one) checks what involves more than one field.
    """
    if not isinstance(values, dict):
        raise ValueError(f"{where} must be a table (dict), got {type(values).__name__}")
    names = {f.name: f for f in fields(obj)}
    changes = {}
    for key, val in values.items():
        if key not in names:
            raise ValueError(f"{where}.{key} is not a parameter; allowed: {', '.join(names)}")
        cur = getattr(obj, key)
        if dataclasses.is_dataclass(cur):
            changes[key] = _override(cur, val, f"{where}.{key}")
        elif isinstance(cur, bool):
            if not isinstance(val, bool):
                raise ValueError(f"{where}.{key} = {val!r} must be true or false")
            changes[key] = val
        elif isinstance(cur, int):  # a count: 4.0 or 4.5 engines is no count
            if isinstance(val, bool) or not isinstance(val, int):
                raise ValueError(f"{where}.{key} = {val!r} must be a whole number")
            changes[key] = check(val, names[key], where)
        elif isinstance(cur, float):
            if isinstance(val, bool) or not isinstance(val, (int, float)):
                raise ValueError(f"{where}.{key} = {val!r} must be a number")
            changes[key] = check(float(val), names[key], where)
        elif isinstance(cur, str):
            if not isinstance(val, str):
                raise ValueError(f"{where}.{key} = {val!r} must be a text")
            changes[key] = val
        else:
            changes[key] = val
    new = dataclasses.replace(obj, **changes)
    if hasattr(new, "validate"):
        new.validate(where)
    return new


class _Params:
    """Mixin: ``from_dict`` / ``to_dict`` for a parameter dataclass."""

    @classmethod
    def from_dict(cls, values=None, where=None):
        """Defaults overridden by the nested dict ``values`` (case-file table)."""
        return _override(cls(), values or {}, where or cls.__name__)

    def to_dict(self):
        """Nested plain dict of every parameter (for reports and recorders)."""
        return dataclasses.asdict(self)


# ------------------------------------------------------------------------------------------
# controllers
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PIParams(_Params):
    """A PI controller ``u = clip(bias + Kff ff + Kp e + xi)``,
    ``dxi/dt = Ki e + (u - u_raw)/T_track``.

    ``e = y - y_set`` if ``increase_when == 'above'`` (a cooling valve opens when too hot),
    ``e = y_set - y`` if ``'below'`` (fuel rises when the speed is low). Gains are in the
    controlled output's units per measurement unit (``Kp``) and per unit-second (``Ki``);
    ``Kff`` is an optional feed-forward gain on a measured disturbance ``ff`` (load
    anticipation; 0: none); ``width`` is the rounding of the smooth saturation, in output
    units. The gains, bias and limits carry the units of the controller's own output and
    measurement (a valve opening 0..1 per K, fuel flow per rpm), so none are declared.
    """

    Kp: float = param(0.0, None, "proportional gain: output per unit of the error e (>= 0: "
                      "increase_when sets the sign)", **NON_NEGATIVE)
    Ki: float = param(1e-3, None, "integral gain: output per unit of the error and second "
                      "(>= 0: increase_when sets the sign)", **NON_NEGATIVE)
    T_track: float = param(30.0, "s", "anti-windup tracking time: the integral follows the "
                           "saturated output at (u - u_raw)/T_track", **POSITIVE)
    bias: float = param(0.5, None, "output at zero error and zero integral, in output units")
    Kff: float = param(0.0, None, "feed-forward gain on the measured disturbance ff, output "
                       "per unit of ff (0: none; only aptms.ipp.controller has such a signal)")
    lo: float = param(0.0, None, "lower limit of the smooth saturation, in output units")
    hi: float = param(1.0, None, "upper limit of the smooth saturation (> lo), in output units")
    width: float = param(0.01, None, "rounding of the smooth saturation, in output units",
                         **POSITIVE)
    increase_when: str = param("above", None, "'above': e = y - y_set (the output rises when "
                               "the measurement is above its set point); 'below': e = y_set - y")

    def validate(self, where):
        if not self.hi > self.lo:
            raise ValueError(f"{where}.hi = {self.hi} must be > lo = {self.lo}")
        if self.increase_when not in ("above", "below"):
            raise ValueError(f"{where}.increase_when = {self.increase_when!r}; "
                             "allowed: 'above', 'below'")


# ------------------------------------------------------------------------------------------
# APTMS
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LcaParams(_Params):
    """Liquid-cooled avionics loop (PAO, HX 1 hot side)."""

    pao_flow: float = param(1.8144, "kg/s", "PAO flow, constant (docs/model.md §6; HX 1 design "
                            "hot flow)", **POSITIVE)
    pao_mass: float = param(45.0, "kg", "PAO hold-up of reservoir, lines and cold plates "
                            "(about 56 L)", **POSITIVE)
    metal_heat_capacity: float = param(2.0e4, "J/K", "heat capacity of the wetted metal (cold "
                                       "plates, reservoir shell)", **NON_NEGATIVE)
    #: The HX 1 design point gives an outlet of 290.3 K (321.56 K in, 122.26 kW); 295 K
    #: leaves the controller authority there.
    T_supply_set: float = param(295.0, "K", "PAO supply temperature set point (HX 1 outlet)",
                                **POSITIVE)
    loop_pressure: float = param(3.0e5, "Pa", "loop pressure reported to the exchanger "
                                 "(liquids: properties do not depend on it)", **POSITIVE)
    #: 2.35 x the 5.1021 design flow: the authority the LCA controller needs at 35 kft.
    hx1_air_max: float = param(12.0, "kg/s", "HX 1 cooling-air flow with the valve fully open "
                               "at rho_ref", **POSITIVE)
    #: The plant gain is ~50 K per unit valve at the design point: Kp keeps the algebraic
    #: loop gain ~0.25, Ki gives a ~30 s closed-loop time constant.
    controller: PIParams = param(
        doc="PI on the HX 1 cooling-air valve (output 0..1), holding the PAO supply "
            "temperature (K)",
        default_factory=lambda: PIParams(
            Kp=0.005, Ki=8.0e-4, T_track=30.0, bias=0.5, lo=0.05, hi=1.0, width=0.01,
            increase_when="above"))


@dataclass(frozen=True)
class CoolingAirParams(_Params):
    """Cooling air of HX 1-3 (HX 1's flow is the LCA valve's; HX 2 and 3 are scheduled).

    Cooling-air ducts (and the HX 5 ram duct) pass a fixed *volume* flow at a given valve
    opening: every cooling-air mass flow here scales with the density of the cooling air at
    its source over ``rho_ref``, so that the exchangers' pressure drops (proportional to
    W**2/rho) fall with altitude instead of growing.
    """

    hx2_ratio: float = param(4.1228 / 0.7696, None, "HX 2 cold flow per unit of air-cycle flow "
                             "at rho_ref: 4.1228 / 0.7696 (design points)", **POSITIVE)
    hx3_ratio: float = param(4.25 / 0.743, None, "HX 3 cold flow per unit of air-cycle flow at "
                             "rho_ref: 4.25 / 0.743 (design points)", **POSITIVE)
    #: Sea-level ISA: the exchangers were sized at 1 atm, so at altitude the ducts pass less
    #: mass and less pressure drop.
    rho_ref: float = param(1.225, "kg/m**3", "density at which the valve-open flows hold "
                           "(sea-level ISA)", **POSITIVE)


@dataclass(frozen=True)
class AirCycleParams(_Params):
    """Bootstrap air cycle on the IPP shaft (HX 2 -> compressor -> HX 3 -> cooling turbine)."""

    #: 1.17 x the HX 2 design hot flow (0.7696 kg/s), the least that carries the 40-kW ACA
    #: peak plus the cockpit.
    W_acm: float = param(0.9, "kg/s", "air-cycle (HPC bleed) flow, held by a flow-control "
                         "valve", **POSITIVE)
    #: The HX 2/3 design temperatures imply ~1.5; 3.0 gives the cooling turbine enough
    #: expansion (exit ~230-240 K) for the cockpit and ACA loads against the cabin-pressure
    #: back pressure.
    PR_design: float = param(3.0, None, "compressor pressure ratio at the design speed",
                             lo=1.0, lo_open=True)
    N_design: float = param(50000.0, "rpm", "design (and set-point) shaft speed of the map",
                            **POSITIVE)
    eta_compressor: float = param(0.78, None, "compressor isentropic efficiency (small radial "
                                  "machine)", **EFFICIENCY)
    eta_turbine: float = param(0.80, None, "cooling-turbine isentropic efficiency (small "
                               "radial machine)", **EFFICIENCY)
    P_cabin_min: float = param(75.26e3, "Pa", "minimum pressure of the conditioned-air plenum "
                               "(cabin altitude 8,000 ft)", **POSITIVE)
    dP_distribution: float = param(5.0e3, "Pa", "distribution pressure drop from the turbine "
                                   "exit to the cabin", **NON_NEGATIVE)


@dataclass(frozen=True)
class IppParams(_Params):
    """Integrated power package: combustor + power turbine on the air-cycle shaft."""

    #: The IPP's load-control valve moves its air with its fuel, ``W_air = W_air_min +
    #: W_fuel / FAR_design``, so that a lightly loaded IPP does not overspeed on the bleed
    #: air's own expansion (with a fixed air flow it would at altitude) and its TIT stays
    #: near the design value.
    W_air_min: float = param(0.1, "kg/s", "combustor air (HPC bleed) at zero fuel flow",
                             **POSITIVE)
    FAR_design: float = param(0.022, None, "fuel-air ratio of the air the load-control valve "
                              "adds with the fuel (W_air = W_air_min + W_fuel / FAR_design)",
                              **POSITIVE)
    eta_burner: float = param(0.99, None, "combustion efficiency", **EFFICIENCY)
    dP_burner_frac: float = param(0.05, None, "fractional total-pressure loss of the combustor",
                                  lo=0.0, hi=1.0, hi_open=True)
    cp_gas: float = param(1150.0, "J/(kg*K)", "hot-gas constant c_p (gamma 1.333 with R of "
                          "air)", **POSITIVE)
    eta_power_turbine: float = param(0.85, None, "power-turbine isentropic efficiency",
                                     **EFFICIENCY)
    exhaust_pressure_ratio: float = param(1.05, None, "exhaust back pressure / ambient pressure "
                                          "(exhaust duct and nozzle)", lo=1.0)
    #: In the mission the electrical balance sets ``P_ipp_load`` from
    #: ``thermal.ipp_electrical_share``.
    P_load: float = param(4.8e5, "W", "shaft load of the IPP starter-generator and accessories: "
                          "the default of the group's input P_ipp_load when it stands alone",
                          **NON_NEGATIVE)
    P_loss_design: float = param(5.0e3, "W", "bearing and windage loss at the design speed "
                                 "(grows with speed squared)", **NON_NEGATIVE)
    #: A real 300-kW spool has ~0.01 and settles in ~1 s, faster than any mission segment
    #: resolves; 0.5 makes the closed-loop speed response ~15 s so that the state is not stiff
    #: (docs/numerics.md 2). Only transients faster than ~30 s are affected.
    J_eff: float = param(0.5, "kg*m**2", "effective polar inertia of the shaft", **POSITIVE)
    N_set: float = param(50000.0, "rpm", "shaft speed set point of the fuel controller",
                         **POSITIVE)
    N_max: float = param(60000.0, "rpm", "shaft speed limit (the upper path constraint on "
                         "N_ipp)", **POSITIVE)
    TIT_max: float = param(1500.0, "K", "turbine-inlet temperature limit (the upper path "
                           "constraint on ipp_TIT)", **POSITIVE)
    #: Load anticipation: a feed-forward of the shaft load ``P_ipp_load`` at ~1/(28 MJ/kg),
    #: the fuel per unit of load at altitude (the integral trims the rest). Without it the
    #: speed sags 9 % while the fans' power ramps up in the take-off acceleration.
    controller: PIParams = param(
        doc="PI on the IPP fuel flow (output kg/s), holding the shaft speed (rpm), with a "
            "feed-forward of the shaft load (W)",
        default_factory=lambda: PIParams(
            Kp=2.0e-6, Ki=1.0e-7, T_track=20.0, bias=0.0, Kff=3.5e-8, lo=0.0, hi=0.08,
            width=5.0e-4, increase_when="below"))


@dataclass(frozen=True)
class CabinParams(_Params):
    """Cockpit and air-cooled avionics (ACA), both cooled by conditioned air."""

    cockpit_fraction: float = param(0.25, None, "fraction of the cooling-turbine flow sent to "
                                    "the cockpit (the rest to the ACA valve)",
                                    lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    W_trim_max: float = param(0.25, "kg/s", "hot trim air (HPC bleed) of the cockpit mixing "
                              "valve when fully open", **NON_NEGATIVE)
    cockpit_heat_capacity: float = param(3.0e5, "J/K", "cockpit heat capacity (structure, "
                                         "consoles, seats, air)", **POSITIVE)
    T_cockpit_set: float = param(298.0, "K", "cockpit temperature set point (exit air; "
                                 "24.85 C)", **POSITIVE)
    effectiveness: float = param(1.0, None, "air-side effectiveness of the cockpit and ACA "
                                 "(1: exit air at the mass temperature)", **EFFICIENCY)
    aero_area: float = param(8.0, "m**2", "canopy/skin area of the cockpit's aero-heating",
                             **NON_NEGATIVE)
    aero_wall_resistance: float = param(0.05, "m**2*K/W", "conduction resistance of canopy and "
                                        "insulation", **NON_NEGATIVE)
    aero_length: float = param(5.0, "m", "running length of the flat-plate correlation of the "
                               "aero-heating", **POSITIVE)
    recovery_factor: float = param(0.89, None, "recovery factor of the adiabatic wall "
                                   "temperature (turbulent, Pr**(1/3))", **FRACTION)
    V_floor: float = param(10.0, "m/s", "speed floor of the aero-heating convection (natural "
                           "convection on the ground)", **POSITIVE)
    cockpit_controller: PIParams = param(
        doc="PI on the trim-air valve (output 0..1), holding the cockpit temperature (K): "
            "opens when the cockpit is below its set point",
        default_factory=lambda: PIParams(
            Kp=0.05, Ki=2.5e-4, T_track=50.0, bias=0.2, lo=0.0, hi=1.0, width=0.01,
            increase_when="below"))


@dataclass(frozen=True)
class AcaParams(_Params):
    """Air-cooled avionics: thermal mass, set point (with its mission step) and valve.

    The avionics run cooler from the start of the high-altitude, high-power segment 3
    (t = 1,000 s): the set point steps from ``T_set_before`` to ``T_set_after`` at
    ``t_step`` along a smooth (tanh) ramp of width ``step_width``.
    """

    heat_capacity: float = param(2.0e5, "J/K", "heat capacity of the avionics racks and "
                                 "chassis (~220 kg of electronics)", **POSITIVE)
    T_set_before: float = param(305.0, "K", "ACA set point before the step", **POSITIVE)
    T_set_after: float = param(300.0, "K", "ACA set point after the step", **POSITIVE)
    t_step: float = param(1000.0, "s", "mission time of the set-point step (start of "
                          "segment 3)")
    step_width: float = param(60.0, "s", "width of the smooth (tanh) ramp of the step",
                              **POSITIVE)
    controller: PIParams = param(
        doc="PI on the ACA supply valve (output 0..1 of the conditioned air left after the "
            "cockpit), holding the ACA temperature (K)",
        default_factory=lambda: PIParams(
            Kp=0.05, Ki=2.5e-4, T_track=50.0, bias=0.6, lo=0.05, hi=1.0, width=0.01,
            increase_when="above"))


@dataclass(frozen=True)
class AptmsParameters(_Params):
    """All APTMS parameters."""

    n_engines: int = param(4, None, "engines whose fan and HPC bleed feed the APTMS (equal to "
                           "engine.n_engines)", lo=1, hi=16)
    lca: LcaParams = param(doc="liquid-cooled avionics loop", default_factory=LcaParams)
    cooling_air: CoolingAirParams = param(doc="cooling air of HX 1-3",
                                          default_factory=CoolingAirParams)
    air_cycle: AirCycleParams = param(doc="bootstrap air cycle on the IPP shaft",
                                      default_factory=AirCycleParams)
    ipp: IppParams = param(doc="integrated power package", default_factory=IppParams)
    cabin: CabinParams = param(doc="cockpit and air-cooled avionics (ACA)",
                               default_factory=CabinParams)
    aca: AcaParams = param(doc="air-cooled avionics", default_factory=AcaParams)


# ------------------------------------------------------------------------------------------
# FTMS
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FuelLineParams(_Params):
    """Tank, boost pump and the main fuel line."""

    W_pump: float = param(13.99, "kg/s", "boost-pump flow, constant (HX 4 design fuel flow "
                          "13.99 kg/s)", **POSITIVE)
    #: Its power ends as heat in the fuel (pump losses plus the line losses downstream).
    dP_pump: float = param(3.5e5, "Pa", "boost-pump pressure rise", **NON_NEGATIVE)
    eta_pump: float = param(0.6, None, "overall (hydraulic x motor) pump efficiency",
                            **EFFICIENCY)
    hx6_fraction: float = param(9.8025 / 13.99, None, "fraction of the line flow through HX 6 "
                                "(the rest bypasses it): 9.8025 / 13.99", **EFFICIENCY)
    #: A value such as 2,000 W/K, ~100 m**2 of wetted skin at 20 W/(m**2 K), lets the skin at
    #: the recovery temperature cool or heat the fuel.
    UA_tank: float = param(0.0, "W/K", "tank-to-skin conductance (0: adiabatic tank, as the "
                           "original)", **NON_NEGATIVE)
    line_pressure: float = param(4.0e5, "Pa", "fuel-line pressure reported to the exchangers",
                                 **POSITIVE)
    T_limit: float = param(332.0, "K", "fuel temperature limit (JP-8, 138 F)", **POSITIVE)


@dataclass(frozen=True)
class FtmsPaoParams(_Params):
    """FTMS PAO loop: PTMSC/ICC -> reservoir -> HX 5 (with bypass) -> HX 4 -> PTMSC."""

    pao_flow: float = param(3.63, "kg/s", "loop flow (HX 4 design cold flow)", **POSITIVE)
    #: Mixing the 254.3 K HX 5 outlet with the bypass at 294.8 K gives the 287.6 K HX 4 inlet.
    hx5_fraction: float = param(0.7257 / 3.63, None, "fraction of the loop flow through HX 5: "
                                "0.7257 / 3.63 (design points)", **EFFICIENCY)
    pao_mass: float = param(40.0, "kg", "PAO hold-up of reservoir and lines", **POSITIVE)
    metal_heat_capacity: float = param(1.5e4, "J/K", "heat capacity of the wetted metal",
                                       **NON_NEGATIVE)
    #: The HX 4 design point gives 294.2 K.
    T_supply_set: float = param(295.0, "K", "set point of the PAO supply to the PTMSC/ICC "
                                "(HX 4 PAO outlet)", **POSITIVE)
    loop_pressure: float = param(3.0e5, "Pa", "loop pressure reported to the exchangers "
                                 "(liquids: properties do not depend on it)", **POSITIVE)
    ram_air_max: float = param(3.4, "kg/s", "HX 5 ram-air flow with the valve fully open at "
                               "rho_ref (1.3 x the 2.6185 design flow)", **POSITIVE)
    rho_ref: float = param(1.225, "kg/m**3", "density at which ram_air_max holds (sea-level "
                           "ISA; the duct passes a fixed volume flow)", **POSITIVE)
    ram_recovery: float = param(DEFAULT_RAM_RECOVERY, None, "total-pressure recovery of the "
                                "ram inlet (fraction of the dynamic rise recovered)",
                                **FRACTION)
    controller: PIParams = param(
        doc="PI on the HX 5 ram-air valve (output 0..1), holding the PAO supply temperature (K)",
        default_factory=lambda: PIParams(
            Kp=0.02, Ki=1.0e-3, T_track=30.0, bias=0.5, lo=0.05, hi=1.0, width=0.01,
            increase_when="above"))


@dataclass(frozen=True)
class EftmsPaoParams(_Params):
    """Engine PAO loop: bearings -> reservoir -> HX 6 hot side -> bearings (no controller)."""

    pao_flow: float = param(2.0971, "kg/s", "loop flow (HX 6 design hot flow)", **POSITIVE)
    pao_mass: float = param(25.0, "kg", "PAO hold-up of reservoir and lines", **POSITIVE)
    metal_heat_capacity: float = param(1.0e4, "J/K", "heat capacity of the wetted metal",
                                       **NON_NEGATIVE)
    loop_pressure: float = param(3.0e5, "Pa", "loop pressure reported to HX 6 (liquids: "
                                 "properties do not depend on it)", **POSITIVE)


@dataclass(frozen=True)
class VcsParams(_Params):
    """Vapor-compression cooler of the recirculated fuel, rejecting to fan air."""

    Q_max: float = param(6.0e4, "W", "evaporator duty at full command", **NON_NEGATIVE)
    eta_carnot: float = param(0.3, None, "fraction of the Carnot COP (second-law efficiency)",
                              **EFFICIENCY)
    dT_evaporator: float = param(5.0, "K", "evaporating temperature below the fuel outlet",
                                 **NON_NEGATIVE)
    dT_condenser: float = param(5.0, "K", "condensing temperature above the condenser-air "
                                "outlet", **NON_NEGATIVE)
    dT_air: float = param(20.0, "K", "condenser-air temperature rise (sets its flow)",
                          **POSITIVE)
    dT_lift_min: float = param(10.0, "K", "minimum temperature lift (caps the COP at "
                               "eta_carnot T_evap / dT_lift_min)", **POSITIVE)
    #: 10 K of margin below the 332 K limit. The VCS only cools: it idles when the fuel is
    #: colder.
    T_fuel_set: float = param(322.0, "K", "fuel-temperature set point of the VCS controller "
                              "(engine-feed fuel)", **POSITIVE)
    controller: PIParams = param(
        doc="PI on the VCS command (output 0..1), holding the engine-feed fuel temperature (K)",
        default_factory=lambda: PIParams(
            Kp=0.5, Ki=5.0e-4, T_track=50.0, bias=0.0, lo=0.0, hi=1.0, width=0.005,
            increase_when="above"))


@dataclass(frozen=True)
class FtmsParameters(_Params):
    """All FTMS parameters (the VCS sits on the FTMS recirculation line)."""

    fuel: FuelLineParams = param(doc="tank, boost pump and the main fuel line",
                                 default_factory=FuelLineParams)
    pao: FtmsPaoParams = param(doc="FTMS PAO loop", default_factory=FtmsPaoParams)
    eftms: EftmsPaoParams = param(doc="engine PAO loop", default_factory=EftmsPaoParams)
    vcs: VcsParams = param(doc="vapor-compression cooler of the recirculated fuel",
                           default_factory=VcsParams)


#: The one controller with a feed-forward signal: the IPP's fuel anticipates its shaft load.
FEEDFORWARD_CONTROLLERS = ("aptms.ipp.controller",)


def _controllers(obj, where):
    """``(dotted name, PIParams)`` of every controller inside a parameter dataclass."""
    for f in fields(obj):
        val = getattr(obj, f.name)
        if isinstance(val, PIParams):
            yield f"{where}.{f.name}", val
        elif dataclasses.is_dataclass(val):
            yield from _controllers(val, f"{where}.{f.name}")


@dataclass(frozen=True)
class ThermalParameters(_Params):
    """APTMS and FTMS parameters together (the ``[thermal]`` table of a case file)."""

    aptms: AptmsParameters = param(doc="all APTMS parameters", default_factory=AptmsParameters)
    ftms: FtmsParameters = param(doc="all FTMS parameters", default_factory=FtmsParameters)

    def validate(self, where):
        for name, ctrl in _controllers(self, ""):
            if ctrl.Kff != 0.0 and name[1:] not in FEEDFORWARD_CONTROLLERS:
                raise ValueError(f"{where}{name}.Kff = {ctrl.Kff}: only "
                                 f"{', '.join(FEEDFORWARD_CONTROLLERS)} has a feed-forward "
                                 "signal (allowed Kff = 0 elsewhere)")
