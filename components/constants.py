"""Physical constants and model-wide defaults: the one place each of them is defined.

Everything is SI (K, Pa, kg, s, W, m) unless the name says otherwise.
"""

#: Universal gas constant, J/(mol K) (CODATA 2018, exact).
R_UNIVERSAL = 8.314462618
#: Molar mass of dry air, kg/mol (US Standard Atmosphere 1976).
M_AIR = 0.0289644
#: Specific gas constant of dry air, J/(kg K).
R_AIR = R_UNIVERSAL / M_AIR
#: Standard gravity, m/s**2.
G0 = 9.80665
#: Standard sea-level pressure, Pa.
P_STD = 101325.0
#: Standard reference temperature of the fixed dead state, K.
T_STD = 298.15

#: Side index convention of every two-stream component: side 0 is the cold fluid (the
#: spec's "side 1"), side 1 the hot fluid (the spec's "side 2").
COLD, HOT = 0, 1
SIDES = ("cold", "hot")

#: Heat-exchanger core materials: density kg/m**3, specific heat J/(kg K), conductivity
#: W/(m K). Aluminium and copper: Kreith, *Principles of Heat Transfer*, appendix table of
#: metals at 20 C (pure aluminium 2,707 / 896 / 204; pure copper 8,954 / 383 / 386).
#: Stainless 316: AISI 316 annealed, ASM handbook values (8,027 / 500 / 16.3).
MATERIALS = {
    "aluminium": {"rho": 2707.0, "cp": 896.0, "k": 204.0},
    "stainless_316": {"rho": 8027.0, "cp": 500.0, "k": 16.3},
    "copper": {"rho": 8954.0, "cp": 383.0, "k": 386.0},
}
DEFAULT_MATERIAL = "aluminium"

#: Overall surface efficiency used when the fin efficiency is fixed (docs/model.md §7.4 step 4).
DEFAULT_ETA_0 = 0.8
#: Gas-side pressure used at the HX design points when a case gives none, Pa.
DEFAULT_DESIGN_PRESSURE = P_STD
#: Pressure-drop window of every exchanger side, Pa (docs/model.md §9).
DP_MIN, DP_MAX = 1.0, 30.0e3
#: ``original``: the original's sizing (properties at the inlet, viscosity at the film
#: temperature, each side's flow area on its own, core-friction pressure drop at the inlet
#: density). ``engineering`` (docs/model.md §7.11): every property at the bulk-mean
#: temperature (iterated with the outlet temperatures), one stack of both sides' layers with
#: the plates' resistance (:mod:`~t2t_mdao.components.hx.stack`), the header-to-header
#: pressure drop with entrance and exit losses, compressible on gas sides
#: (:mod:`~t2t_mdao.components.hx.compressible`), and the core-outlet Mach number.
PHYSICS = ("original", "engineering")

#: Largest core-outlet Mach number of a gas side in the engineering sizing: compact cores
#: are designed well below choking (outlet Mach of 0.2-0.4 is usual practice, Shah & Sekulic
#: sec. 6.2); 0.5 leaves room for the higher flows and lower pressures off design.
DEFAULT_MACH_MAX = 0.5

#: Largest pressure ratio of an exchanger's electric cooling-air fan (engineering physics,
#: docs/model.md §7.11): a single-stage fan; ram-air and ECS fans run at 1.05-1.3, a
#: transonic single-stage fan near 1.5.
DEFAULT_FAN_PR_MAX = 1.3

#: Share of the isentropic dynamic-pressure rise a ram-air inlet recovers (the mission's
#: inlets and the cooling air sized at a flight condition).
DEFAULT_RAM_RECOVERY = 0.9

#: Metres per foot (the profile's and the design conditions' altitudes are in ft).
FT = 0.3048

#: Lower heating value of JP-8, J/kg (docs/model.md §8: the default fuel exergy H*).
LHV_JP8 = 43.2e6
