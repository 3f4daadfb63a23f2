"""Every generic parameter and default of the thermal subsystems (APTMS and FTMS), in one place.

The values are *generic*: the original model's data are not available, so each default is
chosen to be consistent with the heat-exchanger design points of docs/model.md §7.1 (flows,
temperatures and duties) and with ordinary practice, and the reason is written next to it.
A case file overrides any of them with a nested dict, for example::

    params = ThermalParameters.from_dict({"aptms": {"ipp": {"P_load": 2.0e5},
                                                    "aca": {"T_set_after": 298.0}}})

Unknown names and values of the wrong kind raise ``ValueError`` naming the dotted field.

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
from dataclasses import dataclass, field, fields


def _override(obj, values, where):
    """Return a copy of dataclass ``obj`` with the (nested) ``values`` applied."""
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
        elif isinstance(cur, (int, float)):
            if isinstance(val, bool) or not isinstance(val, (int, float)):
                raise ValueError(f"{where}.{key} = {val!r} must be a number")
            changes[key] = type(cur)(val) if isinstance(cur, float) else val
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


def _positive(where, **kv):
    for k, v in kv.items():
        if not v > 0.0:
            raise ValueError(f"{where}.{k} = {v!r} must be > 0")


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
    units.
    """

    Kp: float = 0.0
    Ki: float = 1e-3
    T_track: float = 30.0
    bias: float = 0.5
    Kff: float = 0.0
    lo: float = 0.0
    hi: float = 1.0
    width: float = 0.01
    increase_when: str = "above"

    def validate(self, where):
        _positive(where, T_track=self.T_track, width=self.width)
        if not self.hi > self.lo:
            raise ValueError(f"{where}.hi = {self.hi} must be > lo = {self.lo}")
        if self.increase_when not in ("above", "below"):
            raise ValueError(f"{where}.increase_when = {self.increase_when!r}; "
                             "allowed: 'above', 'below'")
        if self.Ki < 0.0 or self.Kp < 0.0:
            raise ValueError(f"{where}: gains must be >= 0 (the sign is set by increase_when)")


# ------------------------------------------------------------------------------------------
# APTMS
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LcaParams(_Params):
    """Liquid-cooled avionics loop (PAO, HX 1 hot side)."""

    #: PAO flow, kg/s: constant (docs/model.md §6; HX 1 design hot flow).
    pao_flow: float = 1.8144
    #: PAO hold-up of reservoir, lines and cold plates, kg (about 56 L).
    pao_mass: float = 45.0
    #: Heat capacity of the wetted metal (cold plates, reservoir shell), J/K.
    metal_heat_capacity: float = 2.0e4
    #: PAO supply temperature set point (HX 1 outlet), K. The HX 1 design point gives an
    #: outlet of 290.3 K (321.56 K in, 122.26 kW); 295 K leaves the controller authority there.
    T_supply_set: float = 295.0
    #: Loop pressure reported to the exchanger (liquids: properties do not depend on it), Pa.
    loop_pressure: float = 3.0e5
    #: HX 1 cooling-air flow with the valve fully open at rho_ref, kg/s (2.35 x the 5.1021
    #: design flow: the authority the LCA controller needs at 35 kft).
    hx1_air_max: float = 12.0
    #: PI on the HX 1 cooling-air valve (0..1), holding the PAO supply temperature. The plant
    #: gain is ~50 K per unit valve at the design point: Kp keeps the algebraic loop gain
    #: ~0.25, Ki gives a ~30 s closed-loop time constant.
    controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=0.005, Ki=8.0e-4, T_track=30.0, bias=0.5, lo=0.05, hi=1.0, width=0.01,
        increase_when="above"))

    def validate(self, where):
        _positive(where, pao_flow=self.pao_flow, pao_mass=self.pao_mass,
                  hx1_air_max=self.hx1_air_max)


@dataclass(frozen=True)
class CoolingAirParams(_Params):
    """Cooling air of HX 1-3 (HX 1's flow is the LCA valve's; HX 2 and 3 are scheduled).

    Cooling-air ducts (and the HX 5 ram duct) pass a fixed *volume* flow at a given valve
    opening: every cooling-air mass flow here scales with the density of the cooling air at
    its source over ``rho_ref``, so that the exchangers' pressure drops (proportional to
    W**2/rho) fall with altitude instead of growing.
    """

    #: HX 2 cold flow per unit of air-cycle flow at rho_ref: 4.1228 / 0.7696 (design points).
    hx2_ratio: float = 4.1228 / 0.7696
    #: HX 3 cold flow per unit of air-cycle flow at rho_ref: 4.25 / 0.743 (design points).
    hx3_ratio: float = 4.25 / 0.743
    #: density at which the valve-open flows hold, kg/m**3 (sea-level ISA: the exchangers
    #: were sized at 1 atm, so at altitude the ducts pass less mass and less pressure drop).
    rho_ref: float = 1.225


@dataclass(frozen=True)
class AirCycleParams(_Params):
    """Bootstrap air cycle on the IPP shaft (HX 2 -> compressor -> HX 3 -> cooling turbine)."""

    #: Air-cycle (HPC bleed) flow, kg/s, held by a flow-control valve: 1.17 x the HX 2 design
    #: hot flow (0.7696 kg/s), the least that carries the 40-kW ACA peak plus the cockpit.
    W_acm: float = 0.9
    #: Compressor pressure ratio at the design speed. The HX 2/3 design temperatures imply
    #: ~1.5; 3.0 gives the cooling turbine enough expansion (exit ~230-240 K) for the cockpit
    #: and ACA loads against the cabin-pressure back pressure.
    PR_design: float = 3.0
    #: Design (and set-point) shaft speed of the map, rpm.
    N_design: float = 50000.0
    #: Isentropic efficiencies (small radial machines).
    eta_compressor: float = 0.78
    eta_turbine: float = 0.80
    #: Minimum pressure of the conditioned-air plenum (cabin altitude 8,000 ft), Pa.
    P_cabin_min: float = 75.26e3
    #: Distribution pressure drop from the turbine exit to the cabin, Pa.
    dP_distribution: float = 5.0e3

    def validate(self, where):
        _positive(where, W_acm=self.W_acm, N_design=self.N_design,
                  PR_minus_1=self.PR_design - 1.0)
        for k in ("eta_compressor", "eta_turbine"):
            if not 0.0 < getattr(self, k) <= 1.0:
                raise ValueError(f"{where}.{k} must be in (0, 1]")


@dataclass(frozen=True)
class IppParams(_Params):
    """Integrated power package: combustor + power turbine on the air-cycle shaft."""

    #: Combustor air (HPC bleed), kg/s, at the fuel-air ratio below: the IPP's load-control
    #: valve moves its air with its fuel, ``W_air = W_air_min + W_fuel / FAR_design``, so
    #: that a lightly loaded IPP does not overspeed on the bleed air's own expansion (with a
    #: fixed air flow it would at altitude) and its TIT stays near the design value.
    W_air_min: float = 0.1
    FAR_design: float = 0.022
    #: Combustion efficiency and fractional total-pressure loss.
    eta_burner: float = 0.99
    dP_burner_frac: float = 0.05
    #: Hot-gas constant c_p, J/(kg K) (gamma 1.333 with R of air).
    cp_gas: float = 1150.0
    #: Power-turbine isentropic efficiency.
    eta_power_turbine: float = 0.85
    #: Exhaust back pressure / ambient pressure (exhaust duct and nozzle).
    exhaust_pressure_ratio: float = 1.05
    #: Shaft load of the IPP starter-generator and accessories, W: the default of the
    #: group's input ``P_ipp_load`` when it stands alone (in the mission the electrical
    #: balance sets it from ``thermal.ipp_electrical_share``).
    P_load: float = 4.8e5
    #: Bearing and windage loss at the design speed, W (grows with speed squared).
    P_loss_design: float = 5.0e3
    #: Effective polar inertia of the shaft, kg m**2. A real 300-kW spool has ~0.01 and
    #: settles in ~1 s, faster than any mission segment resolves; 0.5 makes the closed-loop
    #: speed response ~15 s so that the state is not stiff (docs/numerics.md 2). Only transients
    #: faster than ~30 s are affected.
    J_eff: float = 0.5
    #: Speed set point and limits.
    N_set: float = 50000.0
    N_max: float = 60000.0
    TIT_max: float = 1500.0
    #: PI on the IPP fuel flow (kg/s), holding the shaft speed, with load anticipation: a
    #: feed-forward of the shaft load ``P_ipp_load`` at ~1/(28 MJ/kg), the fuel per unit of
    #: load at altitude (the integral trims the rest). Without it the speed sags 9 % while the
    #: fans' power ramps up in the take-off acceleration.
    controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=2.0e-6, Ki=1.0e-7, T_track=20.0, bias=0.0, Kff=3.5e-8, lo=0.0, hi=0.08,
        width=5.0e-4, increase_when="below"))

    def validate(self, where):
        _positive(where, W_air_min=self.W_air_min, FAR_design=self.FAR_design,
                  cp_gas=self.cp_gas, J_eff=self.J_eff,
                  N_set=self.N_set)


@dataclass(frozen=True)
class CabinParams(_Params):
    """Cockpit and air-cooled avionics (ACA), both cooled by conditioned air."""

    #: Fraction of the cooling-turbine flow sent to the cockpit (the rest to the ACA valve).
    cockpit_fraction: float = 0.25
    #: Hot trim air (HPC bleed) of the cockpit mixing valve when fully open, kg/s.
    W_trim_max: float = 0.25
    #: Cockpit heat capacity (structure, consoles, seats, air), J/K.
    cockpit_heat_capacity: float = 3.0e5
    #: Cockpit temperature set point (exit air), K (24.85 C).
    T_cockpit_set: float = 298.0
    #: Air-side effectiveness of the cockpit and ACA (1: exit air at the mass temperature).
    effectiveness: float = 1.0
    #: Aero-heating: canopy/skin area, m**2; conduction resistance of canopy and insulation,
    #: m**2 K/W; running length of the flat-plate correlation, m; recovery factor
    #: (turbulent, Pr**(1/3)); speed floor (natural convection on the ground), m/s.
    aero_area: float = 8.0
    aero_wall_resistance: float = 0.05
    aero_length: float = 5.0
    recovery_factor: float = 0.89
    V_floor: float = 10.0
    #: PI on the trim-air valve (0..1): opens when the cockpit is below its set point.
    cockpit_controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=0.05, Ki=2.5e-4, T_track=50.0, bias=0.2, lo=0.0, hi=1.0, width=0.01,
        increase_when="below"))

    def validate(self, where):
        _positive(where, cockpit_heat_capacity=self.cockpit_heat_capacity,
                  aero_length=self.aero_length, V_floor=self.V_floor)
        if not 0.0 < self.cockpit_fraction < 1.0:
            raise ValueError(f"{where}.cockpit_fraction must be in (0, 1)")


@dataclass(frozen=True)
class AcaParams(_Params):
    """Air-cooled avionics: thermal mass, set point (with its mission step) and valve."""

    #: Heat capacity of the avionics racks and chassis, J/K (~220 kg of electronics).
    heat_capacity: float = 2.0e5
    #: Set point before and after the step, K, the step's time (mission time, s) and the
    #: width of its smooth (tanh) ramp, s: the avionics run cooler from the start of the
    #: high-altitude, high-power segment 3 (t = 1,000 s).
    T_set_before: float = 305.0
    T_set_after: float = 300.0
    t_step: float = 1000.0
    step_width: float = 60.0
    #: PI on the ACA supply valve (0..1 of the conditioned air left after the cockpit).
    controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=0.05, Ki=2.5e-4, T_track=50.0, bias=0.6, lo=0.05, hi=1.0, width=0.01,
        increase_when="above"))

    def validate(self, where):
        _positive(where, heat_capacity=self.heat_capacity, step_width=self.step_width)


@dataclass(frozen=True)
class AptmsParameters(_Params):
    """All APTMS parameters."""

    n_engines: int = 4
    lca: LcaParams = field(default_factory=LcaParams)
    cooling_air: CoolingAirParams = field(default_factory=CoolingAirParams)
    air_cycle: AirCycleParams = field(default_factory=AirCycleParams)
    ipp: IppParams = field(default_factory=IppParams)
    cabin: CabinParams = field(default_factory=CabinParams)
    aca: AcaParams = field(default_factory=AcaParams)


# ------------------------------------------------------------------------------------------
# FTMS
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FuelLineParams(_Params):
    """Tank, boost pump and the main fuel line."""

    #: Boost-pump flow, kg/s, constant (HX 4 design fuel flow 13.99 kg/s).
    W_pump: float = 13.99
    #: Pump pressure rise, Pa, and overall (hydraulic x motor) efficiency. Its power ends as
    #: heat in the fuel (pump losses plus the line losses downstream).
    dP_pump: float = 3.5e5
    eta_pump: float = 0.6
    #: Fraction of the line flow through HX 6 (the rest bypasses it): 9.8025 / 13.99.
    hx6_fraction: float = 9.8025 / 13.99
    #: Tank-to-skin conductance, W/K (0: adiabatic tank, as the original; a value such as
    #: 2,000 W/K, ~100 m**2 of wetted skin at 20 W/(m**2 K), lets the skin at the recovery
    #: temperature cool or heat the fuel).
    UA_tank: float = 0.0
    #: Fuel-line pressure reported to the exchangers, Pa.
    line_pressure: float = 4.0e5
    #: Fuel temperature limit (JP-8, 138 F), K.
    T_limit: float = 332.0

    def validate(self, where):
        _positive(where, W_pump=self.W_pump, eta_pump=self.eta_pump)
        if not 0.0 < self.hx6_fraction <= 1.0:
            raise ValueError(f"{where}.hx6_fraction must be in (0, 1]")


@dataclass(frozen=True)
class FtmsPaoParams(_Params):
    """FTMS PAO loop: PTMSC/ICC -> reservoir -> HX 5 (with bypass) -> HX 4 -> PTMSC."""

    #: Loop flow, kg/s: HX 4 design cold flow.
    pao_flow: float = 3.63
    #: Fraction of the loop flow through HX 5: 0.7257 / 3.63 (design points; mixing the
    #: 254.3 K HX 5 outlet with the bypass at 294.8 K gives the 287.6 K HX 4 inlet).
    hx5_fraction: float = 0.7257 / 3.63
    pao_mass: float = 40.0
    metal_heat_capacity: float = 1.5e4
    #: Set point of the PAO supply to the PTMSC/ICC (HX 4 PAO outlet), K; the HX 4 design
    #: point gives 294.2 K.
    T_supply_set: float = 295.0
    loop_pressure: float = 3.0e5
    #: HX 5 ram-air flow with the valve fully open, kg/s (1.3 x the 2.6185 design flow).
    ram_air_max: float = 3.4
    #: density at which ram_air_max holds, kg/m**3 (sea-level ISA; the duct passes a fixed
    #: volume flow).
    rho_ref: float = 1.225
    #: Total-pressure recovery of the ram inlet (fraction of the dynamic rise recovered).
    ram_recovery: float = 0.9
    #: PI on the HX 5 ram-air valve (0..1).
    controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=0.02, Ki=1.0e-3, T_track=30.0, bias=0.5, lo=0.05, hi=1.0, width=0.01,
        increase_when="above"))


@dataclass(frozen=True)
class EftmsPaoParams(_Params):
    """Engine PAO loop: bearings -> reservoir -> HX 6 hot side -> bearings (no controller)."""

    #: Loop flow, kg/s: HX 6 design hot flow.
    pao_flow: float = 2.0971
    pao_mass: float = 25.0
    metal_heat_capacity: float = 1.0e4
    loop_pressure: float = 3.0e5


@dataclass(frozen=True)
class VcsParams(_Params):
    """Vapor-compression cooler of the recirculated fuel, rejecting to fan air."""

    #: Evaporator duty at full command, W.
    Q_max: float = 6.0e4
    #: Fraction of the Carnot COP (second-law efficiency).
    eta_carnot: float = 0.3
    #: Evaporating temperature below the fuel outlet, condensing temperature above the
    #: condenser-air outlet, K; condenser-air temperature rise (sets its flow), K;
    #: minimum temperature lift (caps the COP at eta T_evap / dT_lift_min), K.
    dT_evaporator: float = 5.0
    dT_condenser: float = 5.0
    dT_air: float = 20.0
    dT_lift_min: float = 10.0
    #: Fuel-temperature set point of the VCS controller (engine-feed fuel), K: 10 K of
    #: margin below the 332 K limit. The VCS only cools: it idles when the fuel is colder.
    T_fuel_set: float = 322.0
    controller: PIParams = field(default_factory=lambda: PIParams(
        Kp=0.5, Ki=5.0e-4, T_track=50.0, bias=0.0, lo=0.0, hi=1.0, width=0.005,
        increase_when="above"))


@dataclass(frozen=True)
class FtmsParameters(_Params):
    """All FTMS parameters (the VCS sits on the FTMS recirculation line)."""

    fuel: FuelLineParams = field(default_factory=FuelLineParams)
    pao: FtmsPaoParams = field(default_factory=FtmsPaoParams)
    eftms: EftmsPaoParams = field(default_factory=EftmsPaoParams)
    vcs: VcsParams = field(default_factory=VcsParams)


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

    aptms: AptmsParameters = field(default_factory=AptmsParameters)
    ftms: FtmsParameters = field(default_factory=FtmsParameters)

    def validate(self, where):
        for name, ctrl in _controllers(self, ""):
            if ctrl.Kff != 0.0 and name[1:] not in FEEDFORWARD_CONTROLLERS:
                raise ValueError(f"{where}{name}.Kff = {ctrl.Kff}: only "
                                 f"{', '.join(FEEDFORWARD_CONTROLLERS)} has a feed-forward "
                                 "signal (allowed Kff = 0 elsewhere)")
