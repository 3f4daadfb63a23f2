"""The turbofan model against pyCycle (docs/model.md §5: thrust and TSFC within 5 %).

pyCycle builds the same engine from its own elements (inlet, fan, splitter, HPC, bleeds,
combustor, HPT, LPT, ducts, mixer, convergent nozzle, shafts) with NASA CEA equilibrium
thermochemistry and its own Newton solver. "Same cycle parameters" means: the same design
point (sea-level static, 88,964 N, T4 1,750 K, BPR 1.8, fan and HPC pressure ratios of the
t2t design), the same losses (inlet recovery, duct, combustor and tailpipe losses, nozzle
velocity coefficient, shaft losses), the same heating value (pyCycle's fuel enthalpy is set
so that its C12H23 releases eta_b * LHV at 298.15 K), isentropic efficiencies equal to the
t2t polytropic ones at the design point, and the same off-design assumptions: the
compressor and turbine maps below have constant efficiency, and the turbine maps have a
constant flow parameter W sqrt(Tt)/Pt (choked nozzle guide vanes), so that pyCycle matches
the components the way the t2t model does. What is then compared is the thermodynamics
(variable-c_p fits vs. CEA), the polytropic-vs-isentropic efficiency difference off design,
the mixer and nozzle models and both solvers.

Measured on this machine (pyCycle 4.4.0, CEA): every point of the reference converges in
about 55 s in total; thrust agrees within 1.4 %, TSFC within 0.6 %, the fuel-flow increments
of fan bleed, HPC bleed and HP offtake at constant thrust within 0.3 %.
"""

import math

import numpy as np
import pytest

from t2t_mdao.components.propulsion import turbofan as tf
from t2t_mdao.components.propulsion.turbofan import gas

pyc = pytest.importorskip("pycycle.api")
om = pytest.importorskip("openmdao.api")
from pycycle.maps.map_data import MapData  # noqa: E402
from pycycle.thermo.cea.thermo_data import janaf  # noqa: E402

LBF = 4.4482216152605
TSFC_US = 3600.0 * LBF / 0.45359237  # kg/(N s) -> lbm/(lbf h)
R_MOL = 8.3144598  # J/(mol K), pyCycle's value


# ------------------------------------------------------------------------------------------
# Cheap checks (default run)
# ------------------------------------------------------------------------------------------
def _nasa_cp(name, T):
    """c_p (J/(mol K)) of a species from pyCycle's NASA 9-coefficient polynomials."""
    d = janaf.products[name]
    out = np.zeros_like(T)
    for a, lo, hi in zip(d["coeffs"], d["ranges"][:-1], d["ranges"][1:]):
        m = (T >= lo) & (T <= hi)
        t = T[m]
        out[m] = R_MOL * (a[0] / t**2 + a[1] / t + a[2] + a[3] * t + a[4] * t**2 + a[5] * t**3
                          + a[6] * t**4)
    return out


def test_gas_fits_match_the_nasa_polynomials():
    # Tolerance: the fits are least-squares polynomials to these data; air within 0.05 %
    # over 200-2200 K; products at f = 0.03 within 0.1 % (the reaction term's 0.6 % error
    # weighs about 6 % in the mixture).
    T = np.linspace(200.0, 2200.0, 401)
    x = {"N2": 0.78084, "O2": 0.20946, "Ar": 0.00970}
    cp_air = sum(v * _nasa_cp(k, T) for k, v in x.items()) / gas.M_AIR_TF
    np.testing.assert_allclose(gas.air_cp(T), cp_air, rtol=5e-4)
    f = 0.03
    cp_d = (12 * _nasa_cp("CO2", T) + 11.5 * _nasa_cp("H2O", T) - 17.75 * _nasa_cp("O2", T)) \
        / gas.M_FUEL
    np.testing.assert_allclose(gas.products_cp(T, f), (cp_air + f * cp_d) / (1 + f), rtol=1e-3)


# ------------------------------------------------------------------------------------------
# The pyCycle reference engine
# ------------------------------------------------------------------------------------------
def _flat_compressor_map():
    """Constant-efficiency compressor: Wc = 100 Nc, PR - 1 = Rline Nc (exact in slinear)."""
    m = MapData()
    m.defaults = {"alphaMap": 0.0, "NcMap": 1.0, "RlineMap": 2.0}
    m.RlineStall = 0.01
    m.alphaMap = np.array([0.0, 90.0])
    m.NcMap = np.linspace(0.2, 1.6, 8)
    m.RlineMap = np.linspace(0.2, 4.0, 8)
    nc, rl = np.meshgrid(m.NcMap, m.RlineMap, indexing="ij")
    m.WcMap = np.stack([100.0 * nc] * 2)
    m.PRmap = np.stack([1.0 + rl * nc] * 2)
    m.effMap = np.ones_like(m.WcMap)
    m.param_data = [{"name": "alphaMap", "values": m.alphaMap, "default": 0.0, "units": None},
                    {"name": "NcMap", "values": m.NcMap, "default": 1.0, "units": "rpm"},
                    {"name": "RlineMap", "values": m.RlineMap, "default": 2.0, "units": None}]
    m.output_data = [{"name": "WcMap", "values": m.WcMap, "default": 100.0, "units": "lbm/s"},
                     {"name": "effMap", "values": m.effMap, "default": 1.0, "units": None},
                     {"name": "PRmap", "values": m.PRmap, "default": 3.0, "units": None}]
    return m


def _flat_turbine_map():
    """Choked, constant-efficiency turbine: constant flow parameter Wp and efficiency."""
    m = MapData()
    m.defaults = {"alphaMap": 1.0, "NpMap": 100.0, "PRmap": 3.0}
    m.alphaMap = np.array([1.0, 2.0])
    m.NpMap = np.linspace(20.0, 300.0, 8)
    m.PRmap = np.linspace(1.05, 12.0, 8)
    m.WpMap = np.full((2, 8, 8), 100.0)
    m.effMap = np.ones((2, 8, 8))
    m.param_data = [{"name": "alphaMap", "values": m.alphaMap, "default": 1.0, "units": None},
                    {"name": "NpMap", "values": m.NpMap, "default": 100.0, "units": "rpm"},
                    {"name": "PRmap", "values": m.PRmap, "default": 3.0, "units": None}]
    m.output_data = [{"name": "WpMap", "values": m.WpMap, "default": 100.0, "units": "lbm/s"},
                     {"name": "effMap", "values": m.effMap, "default": 1.0, "units": None}]
    return m


CMAP, TMAP = _flat_compressor_map(), _flat_turbine_map()


class MixedTurbofan(pyc.Cycle):
    """pyCycle two-spool mixed-flow turbofan with customer bleeds (fan and HPC exit)."""

    def initialize(self):
        self.options.declare("thrust_target", default=False,
                             desc="off design: match net thrust (else T4)")
        super().initialize()

    def setup(self):
        design = self.options["design"]
        self.options["thermo_method"] = "CEA"
        self.options["thermo_data"] = janaf
        add = self.add_subsystem
        add("fc", pyc.FlightConditions())
        add("inlet", pyc.Inlet())
        add("fan", pyc.Compressor(map_data=CMAP, map_extrap=True),
            promotes_inputs=[("Nmech", "LP_Nmech")])
        add("splitter", pyc.Splitter())
        add("hpc", pyc.Compressor(map_data=CMAP, map_extrap=True),
            promotes_inputs=[("Nmech", "HP_Nmech")])
        add("bld3", pyc.BleedOut(bleed_names=["cust"]))
        add("burner", pyc.Combustor(fuel_type="Jet-A(g)"))
        add("hpt", pyc.Turbine(map_data=TMAP, map_extrap=True),
            promotes_inputs=[("Nmech", "HP_Nmech")])
        add("lpt", pyc.Turbine(map_data=TMAP, map_extrap=True),
            promotes_inputs=[("Nmech", "LP_Nmech")])
        add("lpt_duct", pyc.Duct())
        add("byp_bld", pyc.BleedOut(bleed_names=["fanbld"]))
        add("bypass_duct", pyc.Duct())
        add("mixer", pyc.Mixer(designed_stream=1))
        add("mixer_duct", pyc.Duct())
        add("nozz", pyc.Nozzle(nozzType="CV", lossCoef="Cv"))
        add("lp_shaft", pyc.Shaft(num_ports=2), promotes_inputs=[("Nmech", "LP_Nmech")])
        add("hp_shaft", pyc.Shaft(num_ports=2), promotes_inputs=[("Nmech", "HP_Nmech")])
        add("perf", pyc.Performance(num_nozzles=1, num_burners=1))
        for a, b in (("fc", "inlet"), ("inlet", "fan"), ("fan", "splitter"),
                     ("bld3", "burner"), ("burner", "hpt"), ("hpt", "lpt"), ("lpt", "lpt_duct"),
                     ("byp_bld", "bypass_duct"), ("mixer", "mixer_duct"), ("mixer_duct", "nozz"),
                     ("hpc", "bld3")):
            self.pyc_connect_flow(f"{a}.Fl_O", f"{b}.Fl_I")
        self.pyc_connect_flow("splitter.Fl_O1", "hpc.Fl_I")
        self.pyc_connect_flow("splitter.Fl_O2", "byp_bld.Fl_I")
        self.pyc_connect_flow("lpt_duct.Fl_O", "mixer.Fl_I1")
        self.pyc_connect_flow("bypass_duct.Fl_O", "mixer.Fl_I2")
        for src, tgt in (("inlet.Fl_O:tot:P", "perf.Pt2"), ("hpc.Fl_O:tot:P", "perf.Pt3"),
                         ("burner.Wfuel", "perf.Wfuel_0"), ("inlet.F_ram", "perf.ram_drag"),
                         ("nozz.Fg", "perf.Fg_0"), ("fan.trq", "lp_shaft.trq_0"),
                         ("lpt.trq", "lp_shaft.trq_1"), ("hpc.trq", "hp_shaft.trq_0"),
                         ("hpt.trq", "hp_shaft.trq_1"), ("fc.Fl_O:stat:P", "nozz.Ps_exhaust")):
            self.connect(src, tgt)
        bal = add("balance", om.BalanceComp())
        if design:
            bal.add_balance("W", lower=1.0, upper=1000.0, units="lbm/s", eq_units="lbf", val=300.0)
            self.connect("balance.W", "fc.W")
            self.connect("perf.Fn", "balance.lhs:W")
            bal.add_balance("FAR", eq_units="degR", lower=1e-4, upper=0.06, val=0.028)
            self.connect("balance.FAR", "burner.Fl_I:FAR")
            self.connect("burner.Fl_O:tot:T", "balance.lhs:FAR")
            for tb, sh in (("lpt", "lp_shaft"), ("hpt", "hp_shaft")):
                bal.add_balance(f"{tb}_PR", val=3.0, lower=1.001, upper=10.0, eq_units="hp",
                                rhs_val=0.0)
                self.connect(f"balance.{tb}_PR", f"{tb}.PR")
                self.connect(f"{sh}.pwr_net", f"balance.lhs:{tb}_PR")
        else:
            bal.add_balance("W", lower=1.0, upper=1000.0, units="lbm/s", eq_units="inch**2",
                            val=200.0)
            self.connect("balance.W", "fc.W")
            self.connect("nozz.Throat:stat:area", "balance.lhs:W")
            # the bypass ratio makes the static pressures at the mixer inlets equal
            bal.add_balance("BPR", lower=0.2, upper=6.0, eq_units="psi", val=1.8)
            self.connect("balance.BPR", "splitter.BPR")
            self.connect("mixer.Fl_I1_calc:stat:P", "balance.lhs:BPR")
            self.connect("bypass_duct.Fl_O:stat:P", "balance.rhs:BPR")
            thrust = self.options["thrust_target"]
            bal.add_balance("FAR", lower=1e-4, upper=0.06, val=0.02,
                            eq_units="lbf" if thrust else "degR")
            self.connect("balance.FAR", "burner.Fl_I:FAR")
            self.connect("perf.Fn" if thrust else "burner.Fl_O:tot:T", "balance.lhs:FAR")
            for spool in ("LP", "HP"):
                bal.add_balance(f"{spool}_Nmech", val=5000.0, units="rpm", lower=100.0,
                                eq_units="hp", rhs_val=0.0)
                self.connect(f"balance.{spool}_Nmech", f"{spool}_Nmech")
                self.connect(f"{spool.lower()}_shaft.pwr_net", f"balance.lhs:{spool}_Nmech")
        newton = self.nonlinear_solver = om.NewtonSolver()
        for k, v in dict(atol=1e-6, rtol=1e-10, iprint=-1, maxiter=40, solve_subsystems=True,
                         max_sub_solves=100, reraise_child_analysiserror=False,
                         err_on_non_converge=True).items():
            newton.options[k] = v
        newton.linesearch = om.BoundsEnforceLS()
        newton.linesearch.options["bound_enforcement"] = "scalar"
        newton.linesearch.options["iprint"] = -1
        self.linear_solver = om.DirectSolver()
        super().setup()


#: Off-design points: (altitude ft, Mach, T4 K or None, net thrust N or None,
#: fan bleed fraction of the bypass flow, HPC bleed fraction of the core flow, HP offtake W)
POINTS = {
    "CRZ_MAX": (35000.0, 0.8, 1750.0, None, 0.0, 0.0, 0.0),
    "MID_MAX": (20000.0, 0.5, 1750.0, None, 0.0, 0.0, 0.0),
    "CRZ_PART": (35000.0, 0.8, None, 20e3, 0.0, 0.0, 0.0),
    "CRZ_FANBLD": (35000.0, 0.8, None, 20e3, 0.04, 0.0, 0.0),
    "CRZ_HPCBLD": (35000.0, 0.8, None, 20e3, 0.0, 0.025, 0.0),
    "CRZ_HPX": (35000.0, 0.8, None, 20e3, 0.0, 0.0, 150e3),
}
ELEMENT_MN = dict(inlet=0.5, fan=0.45, hpc=0.3, bld3=0.3, burner=0.1, hpt=0.3, lpt=0.35,
                  lpt_duct=0.35, byp_bld=0.45, mixer_duct=0.35)


def pycycle_fuel_enthalpy(heating_value):
    """Enthalpy (J/kg) to give pyCycle's C12H23 the heating value (J/kg) at 298.15 K."""
    def h298(name):
        a, T = janaf.products[name]["coeffs"][0], 298.15
        return R_MOL * T * (-a[0] / T**2 + a[1] * math.log(T) / T + a[2] + a[3] * T / 2
                            + a[4] * T**2 / 3 + a[5] * T**3 / 4 + a[6] * T**4 / 5 + a[7] / T)
    w = janaf.element_wts
    M_fuel = (12 * w["C"] + 23 * w["H"]) * 1e-3
    return heating_value + (12 * h298("CO2") + 11.5 * h298("H2O") - 17.75 * h298("O2")) / M_fuel


class MPTurbofan(pyc.MPCycle):
    """Design point (sea-level static) and the off-design points of :data:`POINTS`."""

    def setup(self):
        p = tf.DEFAULT_PARAMETERS
        self.pyc_add_pnt("DESIGN", MixedTurbofan(design=True, thermo_method="CEA"))
        for k, v in ELEMENT_MN.items():
            self.set_input_defaults(f"DESIGN.{k}.MN", v)
        # the bypass-stream Mach number at the mixer sets the mixer areas, as in t2t
        self.set_input_defaults("DESIGN.bypass_duct.MN", p.mach_mixer_bypass)
        self.set_input_defaults("DESIGN.splitter.MN1", 0.3)
        self.set_input_defaults("DESIGN.splitter.MN2", 0.45)
        self.set_input_defaults("DESIGN.LP_Nmech", 5000.0, units="rpm")
        self.set_input_defaults("DESIGN.HP_Nmech", 14000.0, units="rpm")
        for name, val in (("inlet.ram_recovery", p.inlet_recovery),
                          ("burner.dPqP", p.burner_dPqP), ("lpt_duct.dPqP", p.core_duct_dPqP),
                          ("bypass_duct.dPqP", p.bypass_dPqP),
                          ("mixer_duct.dPqP", p.tailpipe_dPqP), ("nozz.Cv", p.nozzle_Cv),
                          ("lp_shaft.fracLoss", 1.0 - p.eta_mech_lp),
                          ("hp_shaft.fracLoss", 1.0 - p.eta_mech_hp)):
            self.pyc_add_cycle_param(name, val)
        self.pyc_add_cycle_param("burner.mix_fuel.mix:h",
                                 pycycle_fuel_enthalpy(p.eta_burner * p.LHV), units="J/kg")
        for name, (alt, mach, T4, Fn, fb, hb, hpx) in POINTS.items():
            self.pyc_add_pnt(name, MixedTurbofan(design=False, thermo_method="CEA",
                                                 thrust_target=Fn is not None))
            self.set_input_defaults(name + ".fc.alt", alt, units="ft")
            self.set_input_defaults(name + ".fc.MN", mach)
            self.set_input_defaults(name + ".balance.rhs:FAR", T4 if Fn is None else Fn,
                                    units="K" if Fn is None else "N")
            self.set_input_defaults(name + ".byp_bld.fanbld:frac_W", fb)
            self.set_input_defaults(name + ".bld3.cust:frac_W", hb)
            self.set_input_defaults(name + ".hp_shaft.HPX", hpx, units="W")
        self.pyc_use_default_des_od_conns()
        self.pyc_connect_des_od("nozz.Throat:stat:area", "balance.rhs:W")
        super().setup()


def _isa(h):
    """ISA static temperature and pressure (K, Pa) at geopotential altitude h (m)."""
    if h < 11000.0:
        T = 288.15 - 0.0065 * h
        return T, 101325.0 * (T / 288.15) ** 5.25588
    return 216.65, 22632.06 * math.exp(-9.80665 / (287.053 * 216.65) * (h - 11000.0))


def _set_guesses(prob, dz):
    """Design values and starting points; off-design guesses from the t2t model."""
    p, s = dz.params, dz.stations
    prob.set_val("DESIGN.fc.alt", 0.0, units="ft")
    prob.set_val("DESIGN.fc.MN", 1e-6)
    prob.set_val("DESIGN.balance.rhs:W", p.thrust_design, units="N")
    prob.set_val("DESIGN.balance.rhs:FAR", p.T4_max, units="K")
    prob.set_val("DESIGN.fan.PR", dz.fan_PR)
    prob.set_val("DESIGN.hpc.PR", dz.hpc_PR)
    prob.set_val("DESIGN.splitter.BPR", p.BPR)
    for k, eff in tf.design_isentropic_efficiencies(dz).items():
        prob.set_val(f"DESIGN.{k}.eff", eff)
    prob["DESIGN.balance.W"] = dz.W2 / 0.45359237
    prob["DESIGN.balance.FAR"] = s["FAR"]
    prob["DESIGN.balance.hpt_PR"] = s["Pt4"] / s["Pt45"]
    prob["DESIGN.balance.lpt_PR"] = s["Pt45"] / s["Pt5"]
    prob["DESIGN.fc.balance.Pt"] = 14.696
    prob["DESIGN.fc.balance.Tt"] = 518.67
    prob["DESIGN.mixer.balance.P_tot"] = s["Pt6A"] / 6894.757

    def wc(W, T, P):
        return W * math.sqrt(T / 288.15) / (P / 101325.0)

    wc2_d = wc(dz.W2, s["Tt2"], s["Pt2"])
    wc25_d = wc(s["W25"], s["Tt13"], s["Pt13"])
    for name, (alt, mach, T4, Fn, fb, hb, hpx) in POINTS.items():
        Ta, Pa = _isa(alt * 0.3048)
        v, _ = tf.evaluate_turbofan(dict(T_amb=Ta, P_amb=Pa, mach=mach,
                                         thrust_req=Fn if Fn else 1e6), dz, derivatives=False)
        v = {k: float(x[0]) for k, x in v.items()}
        r2 = wc(v["W_air"], v["Tt2"], v["Pt2"]) / wc2_d
        r25 = wc(v["W_core"], v["Tt13"], v["Pt13"]) / wc25_d
        prob[name + ".balance.W"] = v["W_air"] / 0.45359237
        prob[name + ".balance.BPR"] = v["BPR"]
        prob[name + ".balance.FAR"] = v["FAR"]
        prob[name + ".balance.LP_Nmech"] = 5000.0 * r2 * math.sqrt(v["Tt2"] / s["Tt2"])
        prob[name + ".balance.HP_Nmech"] = 14000.0 * r25 * math.sqrt(v["Tt13"] / s["Tt13"])
        prob[name + ".hpt.PR"] = v["Pt4"] / v["Pt45"]
        prob[name + ".lpt.PR"] = v["Pt45"] / v["Pt5"]
        for c, pr, pr_d, r in (("fan", v["fan_PR"], dz.fan_PR, r2),
                               ("hpc", v["hpc_PR"], dz.hpc_PR, r25)):
            prob[name + f".{c}.map.RlineMap"] = (pr - 1.0) / ((pr_d - 1.0) / 2.0 * r)
        prob[name + ".fc.balance.Pt"] = v["Pt2"] / p.inlet_recovery / 6894.757
        prob[name + ".fc.balance.Tt"] = v["Tt2"] * 1.8
        prob[name + ".mixer.balance.P_tot"] = v["Pt6A"] / 6894.757


@pytest.fixture(scope="module")
def comparison():
    """Run pyCycle once (about a minute) and evaluate t2t at the same states.

    The t2t model gets pyCycle's ambient static state and Mach number and the bleed flows
    and offtake pyCycle actually extracted (pyCycle specifies bleeds as flow fractions).
    """
    dz = tf.design_turbofan()
    prob = om.Problem(reports=False)
    prob.model = MPTurbofan()
    prob.setup()
    _set_guesses(prob, dz)
    prob.set_solver_print(level=-1)
    prob.run_model()
    out = {}
    for pt in ("DESIGN",) + tuple(POINTS):
        def g(name, units=None):
            return float(prob.get_val(f"{pt}.{name}", units=units)[0])
        thrust_target = pt != "DESIGN" and POINTS[pt][3] is not None
        inputs = dict(T_amb=g("fc.Fl_O:stat:T", "K"), P_amb=g("fc.Fl_O:stat:P", "Pa"),
                      mach=g("fc.Fl_O:stat:MN"),
                      thrust_req=g("perf.Fn", "N") if thrust_target else 1e6,
                      W_bleed_fan=g("byp_bld.fanbld:stat:W", "kg/s"),
                      W_bleed_hpc=g("bld3.cust:stat:W", "kg/s"), P_offtake=g("hp_shaft.HPX", "W"))
        # at the maximum-thrust points the requirement (1e6 N) saturates the throttle: the
        # delivered point is T4_max to 0.03 % (smooth clip), its TSFC that of maximum thrust
        v, _ = tf.evaluate_turbofan(inputs, dz, derivatives=False)
        v = {k: float(x[0]) for k, x in v.items()}
        F = v["thrust"] if thrust_target else v["thrust_max"]
        out[pt] = dict(
            Fn_pyc=g("perf.Fn", "N"), Wf_pyc=g("burner.Wfuel", "kg/s"),
            W_pyc=g("fc.W", "kg/s"), BPR_pyc=g("splitter.BPR"),
            Fn=F, Wf=v["fuel_flow"] * F / v["thrust"], W=v["W_air"], BPR=v["BPR"],
            ER_pyc=g("mixer.ER") if pt == "DESIGN" else None, inputs=inputs)
    for pt, r in out.items():
        r["TSFC_pyc"] = r["Wf_pyc"] / r["Fn_pyc"] * TSFC_US
        r["TSFC"] = r["Wf"] / r["Fn"] * TSFC_US
        print(f"{pt:11s} Fn pyCycle {r['Fn_pyc']:9.1f} N  t2t {r['Fn']:9.1f} N "
              f"({100 * (r['Fn'] / r['Fn_pyc'] - 1):+.2f} %)   TSFC pyCycle {r['TSFC_pyc']:.4f} "
              f"t2t {r['TSFC']:.4f} lbm/(lbf h) ({100 * (r['TSFC'] / r['TSFC_pyc'] - 1):+.2f} %)")
    return out


@pytest.mark.slow
def test_design_point_matches_pycycle(comparison):
    # Same rated thrust at the same T4 and pressure ratios; tolerance 2 % on air flow and
    # TSFC and 5 % on the mixer pressure ratio (whose design value 1.05 t2t imposes through
    # the fan pressure ratio, and which pyCycle computes with its own thermochemistry).
    r = comparison["DESIGN"]
    assert r["Fn_pyc"] == pytest.approx(tf.DEFAULT_PARAMETERS.thrust_design, rel=1e-6)
    assert r["W"] == pytest.approx(r["W_pyc"], rel=0.02)
    assert r["TSFC"] == pytest.approx(r["TSFC_pyc"], rel=0.02)
    assert r["ER_pyc"] == pytest.approx(tf.DEFAULT_PARAMETERS.mixer_ER, rel=0.05)


@pytest.mark.slow
@pytest.mark.parametrize("point", ["DESIGN", "CRZ_MAX", "MID_MAX", "CRZ_PART"])
def test_thrust_and_tsfc_within_5_percent(comparison, point):
    # docs/model.md §5: thrust and TSFC within 5 % at three flight conditions (sea-level static,
    # M0.8/35 kft, M0.5/20 kft at T4_max), plus part-power TSFC at cruise (thrust matched).
    r = comparison[point]
    assert r["Fn"] == pytest.approx(r["Fn_pyc"], rel=0.05)
    assert r["TSFC"] == pytest.approx(r["TSFC_pyc"], rel=0.05)
    # the two off-design solutions are the same operating point: bypass ratio within 2 %
    assert r["BPR"] == pytest.approx(r["BPR_pyc"], rel=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("point", ["CRZ_FANBLD", "CRZ_HPCBLD", "CRZ_HPX"])
def test_bleed_and_offtake_cost_fuel_like_pycycle(comparison, point):
    # Fuel-flow increment at constant thrust (20 kN, M0.8/35 kft) for the same fan bleed
    # (1.4 kg/s), HPC bleed (0.46 kg/s) or HP offtake (150 kW) in both models. Same sign, and
    # magnitude within 15 %: an increment of ~2-3.5 % of fuel flow is a difference of two
    # solutions, so each model's 0.3-0.6 % level difference may show up as up to ~0.5 % of
    # the increment per 0.1 % of level; 15 % leaves room for that without letting a missing
    # or doubled penalty through (measured: within 0.3 %).
    base, r = comparison["CRZ_PART"], comparison[point]
    d_pyc = r["Wf_pyc"] / base["Wf_pyc"] - 1.0
    d_t2t = r["Wf"] / base["Wf"] - 1.0
    print(f"{point}: fuel-flow increment pyCycle {100 * d_pyc:.3f} %, t2t {100 * d_t2t:.3f} %")
    assert d_pyc > 0 and d_t2t > 0
    assert d_t2t == pytest.approx(d_pyc, rel=0.15)
