"""Test-only helpers of the thermal subsystem tests: a stand-in exchanger and test problems.

The real exchangers (transient OSF and lumped models) are built elsewhere; to close the
APTMS and FTMS loops in tests we use an effectiveness exchanger of fixed ``eps``:
``Q = eps C_min (T_hot,in - T_cold,in)``, outlets from enthalpy, so that its own energy
balance is exact and every loop balance can be checked to round-off.
"""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.properties.media import get_medium

#: HX design points (docs/model.md §7.1): media (cold, hot), T_cold, mdot_cold, T_hot, mdot_hot, Q.
DESIGN = {
    "hx1": (("air", "pao"), 284.45, 5.1021, 321.56, 1.8144, 122260.0),
    "hx2": (("air", "air"), 274.36, 4.1228, 354.19, 0.7696, 40900.0),
    "hx3": (("air", "air"), 270.76, 4.25, 345.42, 0.743, 33900.0),
    "hx4": (("pao", "jp8"), 287.57, 3.63, 294.79, 13.99, 50000.0),
    "hx5": (("air", "pao"), 254.04, 2.6185, 294.78, 0.7257, 60000.0),
    "hx6": (("jp8", "pao"), 289.09, 9.8025, 296.12, 2.0971, 24786.0),
}


def design_UA(name):
    """Conductance UA (W/K) of a counter-flow exchanger meeting the design point exactly."""
    media, Tc, Wc, Th, Wh, Q = DESIGN[name]
    Cc = Wc * get_medium(media[0]).h(Tc)[1]
    Ch = Wh * get_medium(media[1]).h(Th)[1]
    Cmin, Cmax = min(Cc, Ch), max(Cc, Ch)
    eps, Cr = Q / (Cmin * (Th - Tc)), Cmin / Cmax
    ntu = np.log((eps - 1.0) / (Cr * eps - 1.0)) / (Cr - 1.0)
    return ntu * Cmin


class StandInHX(om.ExplicitComponent):
    """Counter-flow epsilon-NTU exchanger of fixed conductance UA (side 0 cold, side 1 hot).

    A test helper: ``Q = eps(NTU, Cr) C_min (T_hot,in - T_cold,in)``, outlets from enthalpy
    (exact energy balance). With ``UA=None`` the effectiveness is the fixed ``eps``.
    Inputs: T_in, mdot, P_in ((nn, 2)). Outputs: T_out ((nn, 2), K), Q ((nn,), W, hot to
    cold), dP ((nn, 2), Pa, ``dP_frac * P_in``).
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int)
        self.options.declare("media", types=tuple, desc="(cold, hot) medium names")
        self.options.declare("eps", types=float, default=0.8)
        self.options.declare("UA", default=None, allow_none=True)
        self.options.declare("dP_frac", types=float, default=0.0)

    def setup(self):
        nn = self.options["num_nodes"]
        self._m = [get_medium(n) for n in self.options["media"]]
        self.add_input("T_in", val=np.tile([280.0, 320.0], (nn, 1)), units="K")
        self.add_input("mdot", val=np.ones((nn, 2)), units="kg/s")
        self.add_input("P_in", val=1e5 * np.ones((nn, 2)), units="Pa")
        self.add_output("T_out", val=np.tile([290.0, 310.0], (nn, 1)), units="K")
        self.add_output("Q", val=np.zeros(nn), units="W")
        self.add_output("dP", val=np.zeros((nn, 2)), units="Pa")
        r2 = np.arange(2 * nn)
        rows = np.repeat(r2, 2)
        cols = (np.repeat(np.arange(nn), 4) * 2 + np.tile([0, 1], 2 * nn))
        self.declare_partials("T_out", ["T_in", "mdot"], rows=rows, cols=cols, method="cs")
        self.declare_partials("Q", ["T_in", "mdot"], rows=np.repeat(np.arange(nn), 2),
                              cols=r2, method="cs")
        self.declare_partials("dP", "P_in", rows=r2, cols=r2, val=self.options["dP_frac"])

    def compute(self, inputs, outputs):
        mc, mh = self._m
        T, W = inputs["T_in"], inputs["mdot"]
        hc, cpc = mc.h(T[:, 0])
        hh, cph = mh.h(T[:, 1])
        Cc, Ch = W[:, 0] * cpc, W[:, 1] * cph
        low = np.real(Cc) < np.real(Ch)
        Cmin = np.where(low, Cc, Ch)
        Cmax = np.where(low, Ch, Cc)
        UA = self.options["UA"]
        if UA is None:
            eps = self.options["eps"]
        else:
            ntu, cr = UA / Cmin, Cmin / Cmax
            e = np.exp(-ntu * (1.0 - cr))
            near = np.abs(np.real(1.0 - cr)) < 1e-6
            eps = np.where(near, ntu / (1.0 + ntu), (1.0 - e) / (1.0 - cr * e + near))
        Q = eps * Cmin * (T[:, 1] - T[:, 0])
        outputs["Q"] = Q
        outputs["T_out"][:, 0] = mc.T_from_h(hc + Q / W[:, 0], T[:, 0])
        outputs["T_out"][:, 1] = mh.T_from_h(hh - Q / W[:, 1], T[:, 1])
        outputs["dP"] = self.options["dP_frac"] * inputs["P_in"]


#: Fixed effectiveness of the air-cycle stand-ins. With the conductance of their design
#: points (HX 3: ~750 W/K, sized for 33.9 kW) the air cycle cannot cool compressor air of
#: pressure ratio 3 enough for the 40-kW ACA peak (see the report); the tests of the
#: controls and balances use a capable exchanger instead.
FIXED_EPS = {"hx1": 0.85, "hx2": 0.8, "hx3": 0.8}


def add_standins(model, names, nn, dP_frac=0.02, prefix="", fixed_eps=FIXED_EPS):
    """Add a :class:`StandInHX` for each exchanger name and connect it.

    Design-point conductance unless the exchanger has a fixed effectiveness in
    ``fixed_eps``; the air-cycle exchangers (hx2, hx3) lose ``dP_frac`` of their inlet
    pressure per side.
    """
    for name in names:
        dpf = dP_frac if name in ("hx2", "hx3") else 0.0
        if name in fixed_eps:
            kw = {"eps": fixed_eps[name]}
        else:
            kw = {"UA": design_UA(name)}
        model.add_subsystem(f"{name}_model", StandInHX(num_nodes=nn, media=DESIGN[name][0],
                                                       dP_frac=dpf, **kw))
        for v in ("T_in", "mdot", "P_in"):
            model.connect(f"{prefix}{name}_{v}", f"{name}_model.{v}")
        model.connect(f"{name}_model.T_out", f"{prefix}{name}_T_out")
        if dpf > 0.0:
            model.connect(f"{name}_model.dP", f"{prefix}{name}_dP")


def newton(model):
    """Solvers for the loops closed through the stand-ins: Gauss-Seidel (the couplings are
    weak and mostly feed-forward, and it is robust from any start), a direct linear solver."""
    model.nonlinear_solver = om.NonlinearBlockGS(maxiter=200, atol=1e-10, rtol=1e-13,
                                                 iprint=-1, err_on_non_converge=True,
                                                 use_aitken=True)
    model.linear_solver = om.DirectSolver()


def flight_condition(name):
    """Flight condition and engine states of the tests (generic, documented here).

    The engine states are those of a fan of pressure ratio 1.6 (efficiency 0.9) and a
    low-stage HPC bleed of pressure ratio 1.95 over the fan exit (efficiency 0.85), which
    reproduces the HX 1-2 design inlets at 35 kft, Mach 0.8 (fan exit ~284 K, bleed ~354 K).
    """
    atm = {"SL_M0.45": (288.15, 101325.0, 1.225, 340.29, 0.45),
           "35kft_M0.8": (218.81, 23842.0, 0.3796, 296.54, 0.8)}[name]
    Ta, Pa, rho, a, M = atm
    Tt = Ta * (1 + 0.2 * M**2)
    Pt = Pa * (1 + 0.2 * M**2) ** 3.5
    T_cooling_air = Tt * (1 + (1.6 ** (1 / 3.5) - 1) / 0.9)
    P_cooling_air = 1.6 * Pt
    T_hpc = T_cooling_air * (1 + (1.95 ** (1 / 3.5) - 1) / 0.85)
    P_hpc = 1.95 * P_cooling_air
    return {
        "T_amb": Ta,
        "P_amb": Pa,
        "rho": rho,
        "V": a * M,
        "mach": M,
        "T0": Ta,
        "T_cooling_air": T_cooling_air,
        "P_cooling_air": P_cooling_air,
        "T_hpc": T_hpc,
        "P_hpc": P_hpc,
    }


#: Loads of the tests (W), consistent with the duty tables of cases/data.
LOADS = {"SL_M0.45": {"Q_LCA": 8.0e4, "Q_ACA": 3.2e4, "Q_cockpit": 1.2e4, "Q_PTMSC": 5.2e4,
                      "Q_bearing": 2.48e4, "Q_actuator": 1.05e4, "Q_generator": 3.0e4,
                      "Q_FADEC": 4.0e3, "W_fuel_engines": 2.0, "W_fuel_ipp": 0.037},
         "35kft_M0.8": {"Q_LCA": 1.22e5, "Q_ACA": 4.0e4, "Q_cockpit": 1.2e4, "Q_PTMSC": 6.0e4,
                        "Q_bearing": 2.48e4, "Q_actuator": 3.6e3, "Q_generator": 3.6e4,
                        "Q_FADEC": 4.0e3, "W_fuel_engines": 1.2, "W_fuel_ipp": 0.035}}


def closed_loop(kind, nn, cond, params=None, time=2000.0, T_tank=300.0, m_fuel=2.0e4):
    """A problem with the APTMS or FTMS group (promoted) and its stand-in exchangers.

    Every input is set for the flight condition ``cond`` (same at every node) and the test
    loads; states are left at their defaults (call ``solve_equilibrium`` to settle them).
    """
    from t2t_mdao.components.thermal.aptms import AptmsGroup
    from t2t_mdao.components.thermal.ftms import FtmsGroup
    prob = om.Problem(reports=False)
    m = prob.model
    if kind == "aptms":
        grp = AptmsGroup(num_nodes=nn, **({"params": params} if params else {}))
        names = ("hx1", "hx2", "hx3")
    else:
        grp = FtmsGroup(num_nodes=nn, **({"params": params} if params else {}))
        names = ("hx4", "hx5", "hx6")
    m.add_subsystem(kind, grp, promotes=["*"])
    add_standins(m, names, nn)
    newton(m)
    prob.setup(force_alloc_complex=True)
    fc = flight_condition(cond)
    groups = {
        "aptms": (
            "T_amb",
            "P_amb",
            "rho",
            "V",
            "T0",
            "T_cooling_air",
            "P_cooling_air",
            "T_hpc",
            "P_hpc",
            "Q_LCA",
            "Q_ACA",
            "Q_cockpit",
            "time",
        ),
        "ftms": (
            "T_amb",
            "P_amb",
            "mach",
            "V",
            "T_cooling_air",
            "Q_PTMSC",
            "Q_bearing",
            "Q_actuator",
            "Q_generator",
            "Q_FADEC",
            "W_fuel_engines",
            "W_fuel_ipp",
            "T_tank",
            "m_fuel",
        ),
    }[kind]
    vals = {**fc, **LOADS[cond], "time": time, "T_tank": T_tank, "m_fuel": m_fuel}
    for k in groups:
        prob.set_val(k, vals[k] * np.ones(nn))
    return prob
