"""The registry of the variables the mission ODE's subsystems share.

The subsystems of the mission ODE are coupled through promoted variable names, all listed in
the coupling tables of ``t2t_mdao/mission/ode.py`` (``AIRCRAFT_COUPLINGS``,
``THERMAL_COUPLINGS``, ``COOLING_AIR_COUPLINGS``), and every subsystem reads the flight
condition. :data:`SHARED_VARIABLES` holds the units and the description of each of these
names, once: the components declare them with :func:`add_shared_input` and
:func:`add_shared_output` (in the spirit of Aviary's variable metadata and its
``add_aviary_input`` / ``add_aviary_output``), so both ends of a coupling describe the same
quantity in the same units.

Where a coupling's two ends have different names (``T_fuel_feed`` of the FTMS is ``T_fuel``
of the engines), both names are registered with the same units. The registry holds the
names a component declares under that name; ports of generic elements (an exchanger's
``T_cold_in``, a controller's ``y``, a mixer's ``T_out``) are promoted to a shared name but
keep their own generic declaration. The outputs of dymos' atmosphere (``T_amb``, ``P_amb``,
``rho``) are not ours; OpenMDAO converts their units to those registered here.

Conventions: flows and powers are positive in the direction of the coupling they carry
(drawn from the source, delivered to the target); "per engine" quantities are those of one
of the ``n_engines`` installed engines, totals are of all of them.
"""

from dataclasses import dataclass


@dataclass(frozen=True)
class Var:
    """Metadata of a shared variable.

    Attributes
    ----------
    units : str or None
        OpenMDAO unit string (None: dimensionless).
    desc : str
        What it is, where it comes from and its sign convention.
    """

    units: str | None
    desc: str


_COOLING_AIR_SOURCE = ("the FTMS ram-air inlet ([thermal] cooling_air = 'ram') or the "
                       "engines' fan exit ('fan_bleed')")

#: Every name a coupling of the mission ODE carries, and the flight condition every
#: subsystem reads: ``{name: Var(units, desc)}``.
SHARED_VARIABLES = {
    # --- flight condition (profile, atmosphere, dead state) ---
    "h": Var("m", "geodetic altitude of the flight path (prescribed profile, linear in each "
                  "segment)"),
    "mach": Var(None, "flight Mach number (prescribed profile, linear in each segment)"),
    "T_amb": Var("K", "ambient static temperature at the flight altitude (atmosphere)"),
    "P_amb": Var("Pa", "ambient static pressure at the flight altitude (atmosphere)"),
    "rho": Var("kg/m**3", "ambient air density at the flight altitude (atmosphere)"),
    "T0": Var("K", "dead-state temperature of the exergy balances (local ambient or fixed, "
                   "[exergy] dead_state)"),
    "V": Var("m/s", "true airspeed of the vehicle (AVS: Mach, with its smooth floor, times "
                    "the speed of sound)"),
    # --- air vehicle and engines ---
    "thrust_required": Var("N", "installed net thrust the flight path needs, all engines "
                                "(AVS: drag + climb [+ acceleration] + thermal systems' "
                                "drag)"),
    "thrust_req": Var("N", "net thrust required of one engine (thrust_required / n_engines)"),
    "drag_systems": Var("N", "momentum drag of the air the thermal systems take on board "
                             "(ram air, V W + F_ram_drag), added to the thrust required"),
    "W_fuel_engines": Var("kg/s", "fuel flow burned by all installed engines (to the fuel "
                                  "accounting, the FTMS and the exergy balance)"),
    "P_offtake": Var("W", "HP-shaft power taken from one engine by its generator (REPS); "
                          "positive: power drawn from the shaft"),
    "oil_heat": Var("W", "bearing/oil heat of one engine (its shaft mechanical losses), "
                         "rejected to that engine's PAO loop"),
    "Q_bearing": Var("W", "bearing/oil heat of one engine into the FTMS engine PAO loop (HX 6 "
                          "hot side), the engine's oil_heat"),
    "T_fuel": Var("K", "fuel temperature at the engines' combustor inlet (the FTMS's "
                       "T_fuel_feed)"),
    "T_fuel_feed": Var("K", "fuel temperature the FTMS feeds to the engines (after HX 6 and "
                            "its bypass mix; path-constrained to the fuel limit)"),
    # --- HPC bleed: engines -> bleed conditioning -> APTMS ---
    "T_hpc_exit": Var("K", "HPC-exit total temperature Tt3 of the engines, the state at the "
                           "HPC bleed port (before the bleed conditioning)"),
    "P_hpc_exit": Var("Pa", "HPC-exit total pressure Pt3 of the engines, the state at the HPC "
                            "bleed port (before the bleed conditioning)"),
    "W_bleed": Var("kg/s", "HPC bleed flow through the bleed conditioning (precooler, PRSOV), "
                           "all engines: the APTMS's W_bleed_hpc_total"),
    "T_bleed": Var("K", "temperature of the conditioned HPC bleed (after precooler and PRSOV) "
                        "delivered to the APTMS"),
    "P_bleed": Var("Pa", "pressure of the conditioned HPC bleed (after precooler and PRSOV) "
                         "delivered to the APTMS"),
    "T_hpc": Var("K", "temperature of the HPC bleed air at the APTMS (air cycle's HX 2, IPP "
                      "combustor, cockpit trim air): the conditioned T_bleed"),
    "P_hpc": Var("Pa", "pressure of the HPC bleed air at the APTMS (air cycle's HX 2, IPP "
                       "combustor, cockpit trim air): the conditioned P_bleed"),
    "W_bleed_hpc_total": Var("kg/s", "HPC bleed the APTMS draws (air cycle, IPP combustor, "
                                     "cockpit trim air), all engines"),
    "W_bleed_hpc_per_engine": Var("kg/s", "HPC bleed the APTMS draws from each engine "
                                          "(W_bleed_hpc_total / n_engines)"),
    "W_bleed_hpc": Var("kg/s", "HPC bleed air extracted from one engine at its HPC-exit state "
                               "(the APTMS's W_bleed_hpc_per_engine)"),
    # --- cooling air of HX 1-3 and the VCS condenser ---
    "T_ram": Var("K", "ram-air total temperature at the FTMS ram inlet "
                      "(T_amb (1 + 0.2 M^2))"),
    "P_ram": Var("Pa", "recovered ram-air total pressure at the FTMS ram inlet"),
    "T_fan_exit": Var("K", "fan-exit total temperature Tt13 of the engines, the state at the "
                           "fan bleed port"),
    "P_fan_exit": Var("Pa", "fan-exit total pressure Pt13 of the engines, the state at the fan "
                            "bleed port"),
    "T_cooling_air": Var("K", "temperature of the cooling air of HX 1-3 and the VCS "
                              f"condenser, from {_COOLING_AIR_SOURCE}"),
    "P_cooling_air": Var("Pa", "pressure of the cooling air of HX 1-3 and the VCS condenser, "
                               f"from {_COOLING_AIR_SOURCE}"),
    "W_cooling_air": Var("kg/s", "total cooling air of HX 1-3 and the VCS condenser: ram air "
                                 "(its momentum drag is systems drag) or the fan bleed of all "
                                 "engines, by [thermal] cooling_air"),
    "W_cooling_air_per_engine": Var("kg/s", "cooling air per engine (W_cooling_air / "
                                            "n_engines): the fan bleed of each engine with "
                                            "[thermal] cooling_air = 'fan_bleed'"),
    "W_bleed_fan": Var("kg/s", "fan (bypass) bleed air extracted from one engine at its "
                               "fan-exit state (with fan-bleed cooling air, the APTMS's "
                               "W_cooling_air_per_engine)"),
    "W_vcs_air": Var("kg/s", "VCS condenser air flow (FTMS), drawn from the cooling-air "
                             "source"),
    "W_cooling_air_other": Var("kg/s", "cooling air of users other than HX 1-3 (the VCS "
                                       "condenser's W_vcs_air), part of W_cooling_air"),
    "F_ram_drag": Var("N", "momentum drag of the FTMS's HX 5 ram air (W_ram_air V; the exit "
                           "thrust of the dumped air neglected)"),
    # --- IPP, fuel and electrical power ---
    "W_fuel_ipp": Var("kg/s", "fuel flow burned by the IPP combustor (set by the IPP speed "
                              "controller), drawn through the FTMS"),
    "P_ipp_load": Var("W", "shaft load of the IPP starter-generator: its share of the "
                           "electrical demand over the generator efficiency (REPS)"),
    "Q_generator": Var("W", "heat of the generators' losses (engine-driven and IPP), "
                            "P_demand (1/eta - 1), into the FTMS fuel"),
    "P_pump_elec": Var("W", "electrical power of the FTMS fuel boost pump, a REPS load"),
    "P_vcs_elec": Var("W", "electrical power of the VCS compressor (FTMS), a REPS load"),
    "P_hx_pumping": Var("W", "electrical power of the exchangers' fans and pumps (HX 1-6), a "
                             "REPS load"),
}


def shared_variable(name):
    """The :class:`Var` of a shared variable.

    Raises
    ------
    KeyError
        Naming ``name`` if it is not in :data:`SHARED_VARIABLES`.
    """
    try:
        return SHARED_VARIABLES[name]
    except KeyError:
        raise KeyError(f"{name!r} is not a shared variable of components/variables.py "
                       "(SHARED_VARIABLES)") from None


def _declare(add, name, val, shape, kw):
    var = shared_variable(name)
    fixed = {"units", "desc"} & set(kw)
    if fixed:
        raise TypeError(f"{name}: {sorted(fixed)} come from SHARED_VARIABLES, not the caller")
    return add(name, val=val, shape=shape, units=var.units, desc=var.desc, **kw)


def add_shared_input(comp, name, val, shape=None, **kw):
    """``comp.add_input(name, val, shape, ...)`` with the registry's units and description.

    Parameters
    ----------
    comp : om.ExplicitComponent or om.ImplicitComponent
        The component declaring the input (in its ``setup``).
    name : str
        A key of :data:`SHARED_VARIABLES`.
    val, shape
        Start value and shape, as for ``add_input``.
    **kw
        Passed to ``add_input`` (``tags``, ``shape_by_conn`` ...); not ``units`` or ``desc``
        (the registry's: a ``TypeError``).

    Raises
    ------
    KeyError
        Naming ``name`` if it is not in :data:`SHARED_VARIABLES`.
    """
    return _declare(comp.add_input, name, val, shape, kw)


def add_shared_output(comp, name, val, shape=None, **kw):
    """``comp.add_output(name, val, shape, ...)`` with the registry's units and description.

    Parameters
    ----------
    comp : om.ExplicitComponent or om.ImplicitComponent
        The component declaring the output (in its ``setup``).
    name : str
        A key of :data:`SHARED_VARIABLES`.
    val, shape
        Start value and shape, as for ``add_output``.
    **kw
        Passed to ``add_output`` (``ref``, ``lower``, ``upper``, ``tags`` ...); not ``units``
        or ``desc`` (the registry's: a ``TypeError``).

    Raises
    ------
    KeyError
        Naming ``name`` if it is not in :data:`SHARED_VARIABLES`.
    """
    return _declare(comp.add_output, name, val, shape, kw)
