"""Single-exchanger transient study (docs/model.md §7.6): one sized HX in a dymos phase.

The exchanger (any of the six design points, geometry from the global sizing of docs/model.md §9)
starts at its design-point steady state and is driven over 600 s by smooth ramps of the hot
inlet temperature and hot mass flow (C2 "smootherstep" ramps, so that GaussLobatto, which
does not damp fast modes, sees no steps). The phase is GaussLobatto order 3 with
``solve_segments='forward'`` and a Newton solver (docs/numerics.md); the collocated solution is
then re-integrated with ``traj.simulate(method='BDF')`` at the same nodes and the outlet
temperatures compared. Plots: outlet temperatures and duty over time, temperature profiles
along the exchanger.

Public functions
----------------
``sized_geometry(dp, design)``: the HXSizing outputs the rating models need, at a design.
``global_sizing_geometry(hx_id)``: run the global sizing of one HX and return its geometry.
``hx_time_constants(...)``: wall and fluid time constants of a sized exchanger.
``build_single_hx_problem(...)``: the dymos problem (set up, initial states at equilibrium).
``run_single_hx_study(...)``: build, solve, simulate, plot; returns a results dict.
"""

import tempfile
import time
from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import DEFAULT_MATERIAL, MATERIALS, P_STD, SIDES
from t2t_mdao.components.hx.film_correlations import film_coefficient, side_properties
from t2t_mdao.components.hx.interface import STATIC_INPUTS
from t2t_mdao.components.hx.lumped import LumpedHX, lumped_hx_steady_state
from t2t_mdao.components.hx.transient import (
    DEFAULT_N_AXIAL,
    TransientOSFHX,
    _saturate,
    resolve_dynamic,
    transient_hx_steady_state,
)
from t2t_mdao.config.data import SIZING_VARIABLES
from t2t_mdao.config.sizing_case import load_sizing_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.output import RunFolder, atomic_write_json
from t2t_mdao.studies.hx_sizing import build_hx_sizing_problem, run_global

MODELS = ("transient_osf", "original_lumped")
#: HXSizing outputs (and the L input) that the rating models read, with units.
GEOMETRY_UNITS = {"A_s": "m**2", "A_c": "m**2", "D_h": "m", "alpha": None, "delta": None,
                  "gamma": None, "eta_0": None, "L": "m", "m_metal": "kg", "m_fluid": "kg",
                  "m_hx": "kg", "sigma": None, "h_film": "W/(m**2*K)", "Re": None,
                  "b": "m", "t_f": "m", "phi_fin": None}


# ------------------------------------------------------------------------------------------
# Geometry from the sizing
# ------------------------------------------------------------------------------------------
def _design_from_record(record, bounds):
    """The 11 sizing variables (mm, m) from a ``hx_sizing.json``-style design record."""
    d = {}
    for var in ("s", "h", "l", "t_f", "t"):
        key = var.replace("t_f", "tf")
        d[var] = np.array([record[f"{key}_cold_mm"], record[f"{key}_hot_mm"]])
    d["L"] = np.array(record["L_m"])
    return d


def sized_geometry(dp, design, settings=None, bounds=None):
    """Evaluate the sizing at ``design`` and return what the rating models need.

    Parameters
    ----------
    dp : DesignPoint
    design : dict
        A ``hx_sizing.json`` design record (``s_cold_mm`` ... ``L_m``) or the 11 variables.
    settings, bounds : optional, as for :func:`~t2t_mdao.studies.hx_sizing.build_hx_sizing_problem`

    Returns
    -------
    dict
        ``GEOMETRY_UNITS`` keys as float arrays (SI).
    """
    points, default_bounds, default_settings = load_sizing_case()
    bounds = bounds or default_bounds
    settings = settings or default_settings
    if "L_m" in design:
        design = _design_from_record(design, bounds)
    prob = build_hx_sizing_problem(dp, settings, bounds, name=f"hx_{dp.id}_rating_geometry")
    prob.setup()
    for var in SIZING_VARIABLES:
        prob.set_val(var, design[var], units=bounds.units[var])
    prob.run_model()
    return {k: np.array(prob.get_val(k, units=u), dtype=float).copy()
            for k, u in GEOMETRY_UNITS.items()}


def global_sizing_geometry(hx_id, case=None):
    """Run the global sizing (docs/model.md §9) of exchanger ``hx_id``.

    Returns
    -------
    dp : DesignPoint
    result : dict, the ``run_global`` result
    geometry : dict, :func:`sized_geometry` at the optimum
    """
    points, bounds, settings = load_sizing_case(case)
    hx_id = str(hx_id)
    if hx_id not in points:
        raise UserInputError(f"hx {hx_id!r} is not a known exchanger id; allowed: "
                             f"{', '.join(points)}")
    dp = points[hx_id]
    with tempfile.TemporaryDirectory() as tmp:
        result = run_global(dp, bounds, settings, Path(tmp) / f"hx_{hx_id}_global.sql")
    return dp, result, sized_geometry(dp, result["design"], settings, bounds)


def hx_time_constants(geometry, fluids, T_in, mdot, n_axial=1, correlation="manglik_bergles",
                      material=DEFAULT_MATERIAL):
    """Time constants of a sized exchanger at an operating point.

    Per axial node of an ``n_axial`` discretization (cells as in
    :mod:`~t2t_mdao.components.hx.transient`): fluid cell
    ``tau_f = (m_f/n) c_p / (C + G_eff)`` with ``G_eff = C (exp(G/C) - 1)``,
    ``G = eta_0 h A_s / n``; wall node ``tau_w = (m_metal/n) c_metal / sum G_eff``;
    residence time ``m_f / mdot``.

    Returns
    -------
    dict
        ``tau_wall`` (s), ``tau_fluid`` (2,) s, ``residence`` (2,) s, ``G`` (2,) W/K per
        node, ``C`` (2,) W/K.
    """
    g = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in geometry.items()}
    T_in, mdot = np.asarray(T_in, float), np.asarray(mdot, float)
    h, _, _ = film_coefficient(correlation, fluids, T_in, mdot, g["A_c"], g["D_h"], g["alpha"],
                               g["delta"], g["gamma"], g["L"][0])
    cp = side_properties(fluids, T_in, names=("cp",))["cp"][0]
    C = mdot * cp
    G = g["eta_0"] * h * g["A_s"] / n_axial
    Neff, _ = _saturate(G / C)
    G_eff = C * np.expm1(Neff)
    cw = MATERIALS[material]["cp"]
    return {"tau_wall": float(g["m_metal"][0] / n_axial * cw / np.sum(G_eff)),
            "tau_fluid": g["m_fluid"] / n_axial * cp / (C + G_eff),
            "residence": g["m_fluid"] / mdot, "G": G, "C": C}


# ------------------------------------------------------------------------------------------
# The ODE: smooth ramps of the inlet conditions + the exchanger
# ------------------------------------------------------------------------------------------
def smootherstep(t, t0, t1):
    """C2 ramp 0 -> 1 between ``t0`` and ``t1`` (``6s^5 - 15s^4 + 10s^3``) and d/dt."""
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2), 30.0 * s**2 * (1.0 - s) ** 2 / (t1 - t0)


def ramp_inputs(ramps, t):
    """Inlet temperatures and mass flows of a ramp definition at times ``t``.

    Returns
    -------
    T_in, dT_in/dt, mdot, dmdot/dt : (len(t), 2) arrays
    """
    t = np.asarray(t)
    nn = t.size
    T = np.tile(np.asarray(ramps["T_in0"], dtype=float), (nn, 1)).astype(t.dtype)
    dT = np.zeros_like(T)
    for side, t0, t1, delta in ramps["T_ramps"]:
        w, dw = smootherstep(t, t0, t1)
        T[:, side] = T[:, side] + delta * w
        dT[:, side] = dT[:, side] + delta * dw
    m = np.tile(np.asarray(ramps["mdot0"], dtype=float), (nn, 1)).astype(t.dtype)
    dlnm = np.zeros_like(m)
    for side, t0, t1, factor in ramps["mdot_ramps"]:
        w, dw = smootherstep(t, t0, t1)
        fac = 1.0 + (factor - 1.0) * w
        m[:, side] = m[:, side] * fac
        dlnm[:, side] = dlnm[:, side] + (factor - 1.0) * dw / fac
    return T, dT, m, m * dlnm


class SmoothRampInputs(om.ExplicitComponent):
    """Inlet conditions of one exchanger as smooth ramps in time.

    ``T_in(t) = T_in0 + sum_r dT_r w_r(t)``, ``mdot(t) = mdot0 prod_r (1 + (f_r - 1) w_r(t))``
    with C2 ramps ``w_r`` (:func:`smootherstep`).

    Inputs
    ------
    time : (num_nodes,), s

    Outputs
    -------
    T_in, mdot, P_in : (num_nodes, 2), K, kg/s, Pa;  T0 : (num_nodes,), K

    Options
    -------
    T_in0, mdot0, P_in0 : (2,) initial values; T0 : dead-state temperature, K
    T_ramps : list of (side, t_start, t_end, delta_K)
    mdot_ramps : list of (side, t_start, t_end, factor)
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("T_in0", types=(list, tuple, np.ndarray), desc="initial T_in, K")
        self.options.declare("mdot0", types=(list, tuple, np.ndarray), desc="initial mdot, kg/s")
        self.options.declare("P_in0", default=(P_STD, P_STD), types=(list, tuple, np.ndarray),
                             desc="inlet pressures, Pa")
        self.options.declare("T0", default=288.15, types=float, desc="dead-state temperature, K")
        self.options.declare("T_ramps", default=(), types=(list, tuple),
                             desc="(side, t_start, t_end, delta_K) ramps of the inlet temperature")
        self.options.declare("mdot_ramps", default=(), types=(list, tuple),
                             desc="(side, t_start, t_end, factor) ramps of the mass flow")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_input("time", val=np.zeros(nn), units="s", desc="phase time")
        self.add_output("T_in", val=np.ones((nn, 2)) * 300.0, units="K",
                        desc="inlet temperature of each side")
        self.add_output("mdot", val=np.ones((nn, 2)), units="kg/s", desc="mass flow of each side")
        self.add_output("P_in", val=np.ones((nn, 2)) * P_STD, units="Pa",
                        desc="inlet pressure of each side")
        self.add_output("T0", val=np.ones(nn) * 288.15, units="K", desc="dead-state temperature")
        self._sides = sorted({int(r[0]) for r in self.options["T_ramps"]} |
                             {int(r[0]) for r in self.options["mdot_ramps"]})
        t = np.arange(nn)
        for out, ramps in (("T_in", self.options["T_ramps"]), ("mdot", self.options["mdot_ramps"])):
            sides = sorted({int(r[0]) for r in ramps})
            if sides:
                self.declare_partials(out, "time", rows=(t[:, None] * 2 + np.array(sides)).ravel(),
                                      cols=np.repeat(t, len(sides)))
        self._ramped = {"T_in": sorted({int(r[0]) for r in self.options["T_ramps"]}),
                        "mdot": sorted({int(r[0]) for r in self.options["mdot_ramps"]})}

    def _eval(self, t):
        return ramp_inputs(self.options, t)

    def compute(self, inputs, outputs):
        T, _, m, _ = self._eval(inputs["time"])
        outputs["T_in"] = T
        outputs["mdot"] = m
        outputs["P_in"] = np.tile(np.asarray(self.options["P_in0"], dtype=float),
                                  (inputs["time"].size, 1))
        outputs["T0"] = self.options["T0"]

    def compute_partials(self, inputs, partials):
        _, dT, _, dm = self._eval(inputs["time"])
        if self._ramped["T_in"]:
            partials["T_in", "time"] = dT[:, self._ramped["T_in"]].ravel()
        if self._ramped["mdot"]:
            partials["mdot", "time"] = dm[:, self._ramped["mdot"]].ravel()


class SingleHXODE(om.Group):
    """ODE of the single-exchanger study: :class:`SmoothRampInputs` -> exchanger model.

    Options
    -------
    num_nodes : int
    model : 'transient_osf' or 'original_lumped'
    hx_options : dict, options of the exchanger model (besides num_nodes)
    ramp_options : dict, options of :class:`SmoothRampInputs` (besides num_nodes)
    """

    def initialize(self):
        self.options.declare("num_nodes", default=1, types=int, desc="number of time nodes")
        self.options.declare("model", default="transient_osf", values=MODELS,
                             desc="exchanger model")
        self.options.declare("hx_options", default={}, types=dict, desc="exchanger options")
        self.options.declare("ramp_options", default={}, types=dict, desc="ramp options")

    def setup(self):
        nn = self.options["num_nodes"]
        self.add_subsystem("bc", SmoothRampInputs(num_nodes=nn, **self.options["ramp_options"]),
                           promotes=["*"])
        cls = TransientOSFHX if self.options["model"] == "transient_osf" else LumpedHX
        self.add_subsystem("hx", cls(num_nodes=nn, **self.options["hx_options"]), promotes=["*"])


def default_ramps(dp):
    """The study's inlet history: hot inlet +10 K over 60-180 s, hot flow x0.6 over 300-420 s."""
    return {"T_in0": list(dp.T_in), "mdot0": list(dp.mdot), "P_in0": list(dp.P),
            "T_ramps": [(1, 60.0, 180.0, 10.0)], "mdot_ramps": [(1, 300.0, 420.0, 0.6)]}


def build_single_hx_problem(dp, geometry, model="transient_osf", n_axial=DEFAULT_N_AXIAL,
                            correlation="manglik_bergles", dynamic=None, duration=600.0,
                            num_segments=30, ramps=None, material=DEFAULT_MATERIAL):
    """Set up the dymos problem of one exchanger with its states at the initial equilibrium.

    Returns
    -------
    prob : om.Problem (set up, initial values set; call ``run_model``)
    info : dict with the phase, trajectory, states and options
    """
    import dymos as dm

    if model not in MODELS:
        raise UserInputError(f"model {model!r} is not allowed; allowed: {', '.join(MODELS)}")
    ramps = ramps or default_ramps(dp)
    fluids = tuple(dp.fluids)
    # Initial values: the equilibrium at t = 0 (fixed) and, as the guess at every other
    # node, the quasi-steady trajectory of the inputs. The states are stiff (time constants
    # 1e-4 to 0.4 s against ~20 s segments): a guess off the quasi-steady manifold has rates
    # ~ error / tau, which the Hermite-Simpson midpoint x_c = (x0 + x1)/2 + h/8 (f0 - f1)
    # amplifies by h/(8 tau) ~ 10-100 and drives out of the property range.
    t_guess = np.linspace(0.0, duration, 4 * num_segments + 1)
    T_g, _, m_g, _ = ramp_inputs(ramps, t_guess)
    P_g = np.tile(np.asarray(ramps["P_in0"], dtype=float), (t_guess.size, 1))
    if model == "transient_osf":
        dyn = resolve_dynamic(fluids, dynamic)
        hx_opts = dict(n_axial=n_axial, fluids=fluids, correlation=correlation, dynamic=dyn,
                       material=material)
        hx = TransientOSFHX(**hx_opts)
        init = transient_hx_steady_state(geometry, T_g, m_g, P_g, n_axial=n_axial,
                                         fluids=fluids, correlation=correlation, dynamic=dyn,
                                         material=material)
    else:
        dyn = (True, True) if dynamic is None else tuple(dynamic)
        hx_opts = dict(fluids=fluids, dynamic=dyn, material=material)
        hx = LumpedHX(**hx_opts)
        init = lumped_hx_steady_state(geometry, T_g, m_g, P_g, fluids=fluids, dynamic=dyn)
    states = hx.state_info()
    statics = hx.static_inputs()
    tx = dm.GaussLobatto(num_segments=num_segments, order=3, solve_segments="forward")
    phase = dm.Phase(ode_class=SingleHXODE, transcription=tx,
                     ode_init_kwargs={"model": model, "hx_options": hx_opts,
                                      "ramp_options": ramps})
    phase.set_time_options(fix_initial=True, fix_duration=True, initial_val=0.0,
                           duration_val=duration, units="s", targets=["time"])
    for name, s in states.items():
        phase.add_state(name, shape=s["shape"], rate_source=s["rate_source"],
                        targets=s["targets"], units=s["units"], fix_initial=True, ref=s["ref"],
                        defect_ref=s["defect_ref"])
    for name in statics:
        meta = STATIC_INPUTS.get(name, ((1,), "kg", None, ""))
        phase.add_parameter(name, val=np.reshape(geometry[name], meta[0]), units=meta[1],
                            opt=False, static_target=True, targets=[name])
    for out in ("T_out", "Q", "dP", "Sgen", "Sgen_nodes", "Xdot_des", "T_in", "mdot"):
        phase.add_timeseries_output(out)
    if model == "transient_osf":
        phase.add_timeseries_output("T_fluid")
    phase.nonlinear_solver = om.NewtonSolver(solve_subsystems=True, maxiter=50, atol=1e-8,
                                             rtol=1e-10, stall_limit=5, iprint=-1)
    phase.nonlinear_solver.linesearch = om.BoundsEnforceLS()
    phase.linear_solver = om.DirectSolver()
    phase.set_simulate_options(method="BDF", atol=1e-9, rtol=1e-9, times_per_seg=None)
    traj = dm.Trajectory()
    traj.add_phase("hx", phase)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("traj", traj)
    prob.setup()
    for name in states:
        phase.set_state_val(name, init[name], time_vals=t_guess)
    return prob, {"phase": phase, "traj": traj, "states": states, "hx_options": hx_opts,
                  "initial_states": {k: v[0] for k, v in init.items()},
                  "quasi_steady_guess": init, "guess_times": t_guess, "ramps": ramps,
                  "model": model}


def _ts(prob, name, units=None, prefix="traj.hx.timeseries"):
    return np.array(prob.get_val(f"{prefix}.{name}", units=units))


def run_single_hx_study(hx_id="1", model="transient_osf", n_axial=DEFAULT_N_AXIAL,
                        correlation="manglik_bergles", dynamic=None, num_segments=30,
                        duration=600.0, out=None, geometry=None, case=None, plots=True):
    """Single-HX transient study: solve the phase, re-integrate with BDF, plot.

    Parameters
    ----------
    hx_id : str
        Exchanger id of the design-point table (``'1'`` ... ``'6'``).
    model : 'transient_osf' or 'original_lumped'
    n_axial, correlation, dynamic : transient model options
    num_segments, duration : GaussLobatto segments and phase duration (s)
    out : path-like
        Output folder (``reports/hx_transient_<id>/`` by default).
    geometry : dict, optional
        Sizing outputs to use (the global sizing is run when omitted).

    Returns
    -------
    dict
        ``time`` (s), ``T_out``/``T_out_sim`` (nt, 2) K, ``Q``/``Q_sim`` W,
        ``max_abs_diff_K``, ``min_Sgen_W_per_K``, ``solve_s``, ``simulate_s``, ``plots``,
        ``geometry``, ``design_Q_W``, ``initial_Q_W`` and the settings.
    """
    points, _, _ = load_sizing_case(case)
    hx_id = str(hx_id)
    if hx_id not in points:
        raise UserInputError(f"hx {hx_id!r} is not a known exchanger id; allowed: "
                             f"{', '.join(points)}")
    dp = points[hx_id]
    if geometry is None:
        _, _, geometry = global_sizing_geometry(hx_id, case)
    folder = RunFolder(out, default=f"hx_transient_{hx_id}", kind="hx-transient")
    prob, info = build_single_hx_problem(dp, geometry, model=model, n_axial=n_axial,
                                         correlation=correlation, dynamic=dynamic,
                                         duration=duration, num_segments=num_segments)
    t0 = time.perf_counter()
    prob.run_model()
    solve_s = time.perf_counter() - t0
    traj = info["traj"]
    t0 = time.perf_counter()
    sim = traj.simulate()
    simulate_s = time.perf_counter() - t0
    t = _ts(prob, "time", "s").ravel()
    t_sim = np.array(sim.get_val("traj.hx.timeseries.time", units="s")).ravel()
    T_out = _ts(prob, "T_out", "K")
    T_sim = np.array(sim.get_val("traj.hx.timeseries.T_out", units="K"))
    Q = _ts(prob, "Q", "W").ravel()
    Q_sim = np.array(sim.get_val("traj.hx.timeseries.Q", units="W")).ravel()
    if t_sim.shape == t.shape and np.allclose(t_sim, t):
        T_cmp = T_sim
    else:  # fall back to interpolation of the simulation onto the collocation nodes
        T_cmp = np.stack([np.interp(t, t_sim, T_sim[:, x]) for x in range(2)], axis=-1)
    diff = np.abs(T_out - T_cmp)
    Sgen = _ts(prob, "Sgen_nodes", "W/K")
    res = {"hx_id": hx_id, "name": dp.name, "model": model, "n_axial": n_axial,
           "correlation": correlation, "dynamic": list(info["hx_options"]["dynamic"]),
           "num_segments": num_segments, "duration_s": duration,
           "time": t, "T_out": T_out, "T_out_sim": T_cmp, "Q": Q, "time_sim": t_sim,
           "Q_sim": Q_sim, "T_in": _ts(prob, "T_in", "K"), "mdot": _ts(prob, "mdot", "kg/s"),
           "max_abs_diff_K": float(np.max(diff)), "max_abs_diff_cold_K": float(np.max(diff[:, 0])),
           "max_abs_diff_hot_K": float(np.max(diff[:, 1])),
           "min_Sgen_W_per_K": float(np.min(Sgen)),
           "Xdot_des_W": _ts(prob, "Xdot_des", "W").ravel(),
           "solve_s": solve_s, "simulate_s": simulate_s, "design_Q_W": dp.Q,
           "initial_Q_W": float(Q[0]), "geometry": {k: np.asarray(v).tolist()
                                                    for k, v in geometry.items()},
           "plots": []}
    if model == "transient_osf":
        res["T_fluid"] = _ts(prob, "T_fluid", "K")
        res["T_wall"] = _ts(prob, "T_wall", "K")
    with folder:
        if plots:
            res["plots"] = [folder.final / p.name for p in _write_plots(res, folder.path)]
        summary = {k: v for k, v in res.items()
                   if k not in ("time", "T_out", "T_out_sim", "Q", "time_sim", "Q_sim", "T_in",
                                "mdot", "Xdot_des_W", "T_fluid", "T_wall")}
        summary["plots"] = [p.name for p in res["plots"]]
        atomic_write_json(folder.path / "hx_transient_study.json", summary)
    res["out_dir"] = folder.final
    return res


def _write_plots(res, out_dir):
    """Outlet temperatures, duty and axial profiles as PNG files; returns their paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    paths = []
    t = res["time"]
    title = f"HX {res['hx_id']} {res['name']} ({res['model']}, n = {res['n_axial']})"
    fig = Figure(figsize=(8, 5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(111)
    for x, color in ((0, "tab:blue"), (1, "tab:red")):
        ax.plot(t, res["T_out"][:, x], "o", ms=3, color=color,
                label=f"{SIDES[x]} outlet (GaussLobatto)")
        ax.plot(t, res["T_out_sim"][:, x], "-", color=color, lw=1,
                label=f"{SIDES[x]} outlet (simulate, BDF)")
        ax.plot(t, res["T_in"][:, x], "--", color=color, lw=0.8, label=f"{SIDES[x]} inlet")
    ax.set_xlabel("time, s")
    ax.set_ylabel("temperature, K")
    ax.set_title(f"{title}\nmax |collocation - simulate| = {res['max_abs_diff_K']:.3g} K")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    paths.append(out_dir / "hx_outlet_temperatures.png")
    fig.savefig(paths[-1], dpi=120, bbox_inches="tight")

    fig = Figure(figsize=(8, 4))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(111)
    ax.plot(t, res["Q"] / 1e3, "o", ms=3, label="duty (GaussLobatto)")
    ax.plot(res["time_sim"], res["Q_sim"] / 1e3, "-", lw=1, label="duty (simulate, BDF)")
    ax.axhline(res["design_Q_W"] / 1e3, color="k", ls=":", lw=0.8, label="design duty")
    ax.set_xlabel("time, s")
    ax.set_ylabel("duty hot -> cold, kW")
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    paths.append(out_dir / "hx_duty.png")
    fig.savefig(paths[-1], dpi=120, bbox_inches="tight")

    if "T_fluid" in res:
        n = res["n_axial"]
        TF, TW = res["T_fluid"], res["T_wall"]
        fig = Figure(figsize=(8, 5))
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(111)
        picks = np.unique(np.searchsorted(t, [0.0, 150.0, 300.0, t[-1]]).clip(0, t.size - 1))
        x_faces = np.arange(n + 1) / n  # hot cell k outlet at (k+1)/n, cold cell k outlet at k/n
        x_wall = (np.arange(n) + 0.5) / n
        colors = ("tab:blue", "tab:orange", "tab:green", "tab:purple")
        for i, idx in enumerate(picks):
            c = colors[i % len(colors)]
            hot = np.concatenate([[res["T_in"][idx, 1]], TF[idx, :, 1]])
            cold = np.concatenate([TF[idx, :, 0], [res["T_in"][idx, 0]]])
            ax.plot(x_faces, hot, "-", color=c, label=f"t = {t[idx]:.0f} s")
            ax.plot(x_faces, cold, "--", color=c)
            ax.plot(x_wall, TW[idx], ":", color=c, marker=".", ms=4)
        ax.plot([], [], "k-", label="hot stream")
        ax.plot([], [], "k--", label="cold stream")
        ax.plot([], [], "k:", marker=".", label="wall (node centres)")
        ax.set_xlabel("x / L from the hot inlet")
        ax.set_ylabel("temperature, K")
        ax.set_title(f"{title}: temperature profiles along the exchanger")
        ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
        paths.append(out_dir / "hx_temperature_profiles.png")
        fig.savefig(paths[-1], dpi=120, bbox_inches="tight")
    return paths
