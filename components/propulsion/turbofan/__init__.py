"""Propulsion subsystem (docs/model.md §5): a generic two-spool mixed-flow turbofan.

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
value ``LHV`` (JP-8, 43.2 MJ/kg, the fuel-exergy default of docs/model.md §8) times a combustion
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
are rejected to the engine oil and from there to the engine PAO loop (docs/model.md §5.6 and §6.1).
``eta_mech`` is set so that this is about 25 kW at the sea-level-static design point.

Modules
-------
``parameters``
    :class:`TurbofanParameters`, :data:`DEFAULT_PARAMETERS`, :data:`ENGINE_CASE`,
    :func:`load_engine_parameters`.
``jets``
    Forward-mode derivative arithmetic (:class:`~.jets.Jet`).
``gas``
    Thermally perfect air and combustion products (:class:`~.gas.Gas`).
``inner``
    1-D solves with implicit-function gradients and the cycle's inner states.
``cycle``
    Freestream and the off-design matching residuals and outputs.
``design``
    The design point (:func:`design_turbofan`, :class:`TurbofanDesign`).
``variables``
    Per-node inputs, outputs and installed totals.
``solve``
    The batched Newton solves and :func:`evaluate_turbofan`.
``component``
    The OpenMDAO component :class:`Turbofan`.
"""

from t2t_mdao.components.propulsion.turbofan.component import Turbofan
from t2t_mdao.components.propulsion.turbofan.design import (
    TurbofanDesign,
    design_isentropic_efficiencies,
    design_turbofan,
)
from t2t_mdao.components.propulsion.turbofan.parameters import (
    DEFAULT_PARAMETERS,
    ENGINE_CASE,
    TurbofanParameters,
    load_engine_parameters,
)
from t2t_mdao.components.propulsion.turbofan.solve import TurbofanAnalysisError, evaluate_turbofan
from t2t_mdao.components.propulsion.turbofan.variables import (
    INPUT_NAMES,
    INPUTS,
    OUTPUT_NAMES,
    OUTPUTS,
    TOTALS,
)

__all__ = [
    "DEFAULT_PARAMETERS",
    "ENGINE_CASE",
    "INPUTS",
    "INPUT_NAMES",
    "OUTPUTS",
    "OUTPUT_NAMES",
    "TOTALS",
    "Turbofan",
    "TurbofanAnalysisError",
    "TurbofanDesign",
    "TurbofanParameters",
    "design_isentropic_efficiencies",
    "design_turbofan",
    "evaluate_turbofan",
    "load_engine_parameters",
]
