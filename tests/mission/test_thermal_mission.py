"""The complete tip-to-tail model in the mission: APTMS + FTMS + six exchangers + engines.

A short mission (the first two segments of the profile: the acceleration from Mach 0 and the
transonic climb from 1,000 ft to 35 kft, 483 s) flown with each exchanger model keeps the
default run in minutes; the 12-segment cases are exercised by the ``slow`` tests and
``t2t run``.

Tolerances: the loop energy balances at every collocation node to 1e-6 relative (the
issue's figure; the components close them to round-off, ~1e-12); entropy generation of
every exchanger positive at every node (second law, no tolerance). Collocation against an
independent BDF integration and against a grid of twice the segments: 0.1 % in fuel and
0.5 K in the limit temperatures (the issue's figures); total derivatives against central
finite differences to 1e-5 relative with the Newton tolerances tightened.
"""

import numpy as np
import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.mission.domain import check_phase
from t2t_mdao.mission.problem import simulate_bdf
from t2t_mdao.mission.thermal import HX_IDS
from t2t_mdao.studies.run import run_case

from helpers import short_case_data, solved_mission
from thermal_balances import aptms_balances, ftms_balances


@pytest.fixture(scope="module", params=["transient_osf", "original_lumped"])
def short_mission(request):
    data = short_case_data(hx={"model": request.param})
    return solved_mission(data)


class _NodeValues:
    """``get_val`` of one phase's ODE at its state-discretization nodes, with the names of
    the subsystem tests (``hx4_model.Q`` there is ``hx4.Q`` in the mission)."""

    def __init__(self, prob, phase):
        self.prob, self.path = prob, f"traj.phases.{phase}.rhs_disc"

    def get_val(self, name, units=None):
        name = name.replace("_model.", ".")
        return self.prob.get_val(f"{self.path}.{name}", units=units)


def test_loop_energy_balances_close_at_every_node(short_mission):
    prob, case = short_mission
    for seg in case.segments:
        nodes = _NodeValues(prob, seg.name)
        for name, r in {**aptms_balances(nodes), **ftms_balances(nodes)}.items():
            assert np.all(np.isfinite(r)), (seg.name, name)
            assert np.max(np.abs(r)) < 1e-6, (seg.name, name, np.max(np.abs(r)))


def test_states_finite_physical_and_second_law(short_mission):
    prob, case = short_mission
    thermal = prob.thermal
    for seg in case.segments:
        # the domain the run checks after every phase (exchanger outlets inside the fits)
        check_phase(prob.model._get_subsystem(f"traj.phases.{seg.name}"), seg,
                    thermal.domain_limits())
        ts = f"traj.{seg.name}.timeseries"
        for name in thermal.states():
            v = prob.get_val(f"{ts}.{name}")
            assert np.all(np.isfinite(v)), (seg.name, name)
        for name in ("T_lca", "T_aca", "T_cockpit", "T_tank", "T_ftms_pao", "T_eftms_pao"):
            T = prob.get_val(f"{ts}.{name}", units="K")
            assert np.all((T > 250.0) & (T < 360.0)), (seg.name, name, T.min(), T.max())
        for i in HX_IDS:
            assert np.all(prob.get_val(f"{ts}.hx{i}_Sgen", units="W/K") > 0.0), (seg.name, i)
        # the IPP speed governor (PI with load feed-forward) holds its set point within 8 %
        # through the take-off ramp of the fans' power (measured: +5.6 % as the IPP
        # generator reaches its rating at the end of segment 1); the limit is +20 %
        N, ipp = prob.get_val(f"{ts}.N_ipp", units="rpm"), thermal.params.aptms.ipp
        assert np.all(np.abs(N - ipp.N_set) < 0.08 * ipp.N_set), (seg.name, N.min(), N.max())
        assert np.all(prob.get_val(f"{ts}.ipp_TIT", units="K") < thermal.params.aptms.ipp.TIT_max)


def _series(prob, case, name, units=None):
    return np.concatenate([prob.get_val(f"traj.{seg.name}.timeseries.{name}", units=units).ravel()
                           for seg in case.segments])


def test_every_subsystem_generates_entropy_at_every_node(short_mission):
    # second law, no tolerance: PS, AVS, APTMS, FTMS and the wake (total from the Riggins
    # balance minus the modelled subsystems)
    prob, case = short_mission
    T0 = _series(prob, case, "T0", "K")
    for name in ("Sgen_PS", "Sgen_APTMS", "Sgen_FTMS"):
        assert np.all(_series(prob, case, name, "W/K") > 0.0), name
    for name in ("Xdot_des_AVS", "Xdot_des_wake_unmodelled"):
        assert np.all(_series(prob, case, name, "W") / T0 > 0.0), name


def test_vehicle_exergy_balance_closes_over_the_mission(short_mission):
    # fuel exergy in (from the collocated fuel states) = mechanical work (the change of the
    # vehicle's potential energy, less what the burnt fuel carried away) + the total
    # destruction (subsystems + wake, mission integrals): 0.1 % of the fuel exergy
    prob, case = short_mission
    first, last = (f"traj.{s.name}.timeseries" for s in (case.segments[0], case.segments[-1]))
    burnt = sum(prob.get_val(f"{last}.fuel_used_{c}", units="kg")[-1, 0] for c in ("engine", "ipp"))
    H = prob.get_val(f"{first}.H_star", units="J/kg")[0, 0]
    gj = {k: prob.get_val(f"exergy.{k}", units="J")[0]
          for k in ("X_fuel", "W_mech", "X_des_PS", "X_des_AVS", "X_des_APTMS", "X_des_FTMS",
                    "X_des_wake_unmodelled")}
    e0, e1 = (prob.get_val(f"{ts}.mass", units="kg")[k, 0] * 9.80665
              * prob.get_val(f"{ts}.h", units="m")[k, 0] for ts, k in ((first, 0), (last, -1)))
    kinetic = gj["X_fuel"] - H * burnt  # the burnt fuel's kinetic energy, ~0.1 % of the fuel's
    assert 0.0 < kinetic < 3e-3 * gj["X_fuel"]
    carried = gj["W_mech"] - (e1 - e0)  # = int(mdot_f g h dt) > 0 (fuel burnt aloft)
    assert 0.0 < carried < gj["W_mech"]
    destroyed = sum(v for k, v in gj.items() if k.startswith("X_des"))
    lhs = H * burnt + kinetic
    assert abs(lhs - (e1 - e0 + carried + destroyed)) < 1e-3 * lhs
    assert abs(destroyed - prob.get_val("exergy.X_des_total", units="J")[0]) < 1e-9 * lhs
    # the modelled subsystems: PS and AVS dominate, APTMS + FTMS are a few percent at most
    total = prob.get_val("exergy.X_des_total", units="J")[0]
    assert gj["X_des_PS"] + gj["X_des_AVS"] > 0.5 * total
    assert 0.0 < gj["X_des_APTMS"] + gj["X_des_FTMS"] < 0.05 * total


def test_exchanger_entropy_generation_equals_its_flow_entropy_change(short_mission):
    # at steady state (quasi-steady exchangers) an exchanger's entropy generation is the
    # entropy its two streams carry out minus in: s(T_out, P_in - dP) - s(T_in, P_in) from the
    # fluid property functions (liquids: + v dP / T), independent of the exchanger's own
    # cell-by-cell sign-definite forms; 1e-3 of the flow entropy change (the transient
    # model's axial discretization and its mean-density pressure term)
    from t2t_mdao.components.properties.fluids import get_fluid

    prob, case = short_mission
    for seg in case.segments:
        ode = f"traj.phases.{seg.name}.rhs_disc"
        for i in HX_IDS:
            T_in, T_out = (prob.get_val(f"{ode}.hx{i}.{n}", units="K") for n in ("T_in", "T_out"))
            P_in = prob.get_val(f"{ode}.hx{i}.P_in", units="Pa")
            dP = prob.get_val(f"{ode}.hx{i}.dP", units="Pa")
            mdot = prob.get_val(f"{ode}.hx{i}.mdot", units="kg/s")
            flow = 0.0
            for x, name in enumerate(prob.thermal.fluids[i]):
                f = get_fluid(name)
                ds = (
                    f.entropy(T_out[:, x], P_in[:, x] - dP[:, x])[0]
                    - f.entropy(T_in[:, x], P_in[:, x])[0]
                )
                if not f.is_gas:
                    ds = ds + dP[:, x] / (f.rho(0.5 * (T_in[:, x] + T_out[:, x]))[0]
                                          * 0.5 * (T_in[:, x] + T_out[:, x]))
                flow = flow + mdot[:, x] * ds
            sgen = prob.get_val(f"{ode}.hx{i}.Sgen", units="W/K")
            assert np.max(np.abs(sgen - flow)) < 1e-3 * np.max(np.abs(flow)), (seg.name, i)


def test_ipp_fuel_counts_in_the_mission_fuel(short_mission):
    prob, case = short_mission
    final = f"traj.{case.segments[-1].name}.timeseries"
    used = (prob.get_val(f"{final}.fuel_used_engine", units="kg")[-1, 0]
            + prob.get_val(f"{final}.fuel_used_ipp", units="kg")[-1, 0])
    m0 = case.data["vehicle"]["m_fuel_initial_kg"]
    # the tank loses exactly what the engines and the IPP burn (recirculation returns)
    assert abs(m0 - prob.get_val(f"{final}.m_fuel", units="kg")[-1, 0] - used) < 1e-6 * m0
    assert prob.get_val(f"{final}.fuel_used_ipp", units="kg")[-1, 0] > 0.0


#: States whose collocation and BDF values must agree to 0.5 K.
LIMIT_STATES = ("T_lca", "T_aca", "T_cockpit", "T_tank", "T_ftms_pao", "T_eftms_pao")


def _final_fuel(prob, case):
    ts = f"traj.{case.segments[-1].name}.timeseries"
    return (prob.get_val(f"{ts}.fuel_used_engine", units="kg")[-1, 0]
            + prob.get_val(f"{ts}.fuel_used_ipp", units="kg")[-1, 0])


@pytest.mark.slow
def test_collocation_matches_bdf_simulation(short_mission):
    prob, case = short_mission
    ref = simulate_bdf(prob, case)
    for seg in case.segments:
        t, states = ref[seg.name]
        ts = f"traj.{seg.name}.timeseries"
        t_col = prob.get_val(f"{ts}.time", units="s").ravel() - seg.t_start
        for name in LIMIT_STATES:
            col = np.interp(t, t_col, prob.get_val(f"{ts}.{name}", units="K").ravel())
            assert np.max(np.abs(col - states[name].ravel())) < 0.5, (seg.name, name)
    t, states = ref[case.segments[-1].name]
    bdf = states["fuel_used_engine"][-1, 0] + states["fuel_used_ipp"][-1, 0]
    assert abs(_final_fuel(prob, case) - bdf) < 1e-3 * bdf


@pytest.mark.slow
def test_grid_convergence(short_mission):
    prob, case = short_mission
    m = case.data["mission"]
    fine, fcase = solved_mission(short_case_data(hx={"model": case.data["hx"]["model"]},
                                         mission={"segment_length_s": 0.5 * m["segment_length_s"],
                                                  "min_segments": 2 * m["min_segments"]}))
    assert abs(_final_fuel(fine, fcase) - _final_fuel(prob, case)) < 1e-3 * _final_fuel(prob, case)
    for seg in case.segments:
        for name in LIMIT_STATES:
            a = prob.get_val(f"traj.{seg.name}.timeseries.{name}", units="K")[-1, 0]
            b = fine.get_val(f"traj.{seg.name}.timeseries.{name}", units="K")[-1, 0]
            assert abs(a - b) < 0.5, (seg.name, name, a, b)


@pytest.mark.slow
def test_total_derivatives_wrt_the_18_hx_variables():
    # the derivatives' exactness does not depend on the grid: 100 s segments, on which the
    # perturbed Newton solves reach the 1e-9 tolerance the finite differences need
    data = short_case_data(solver={"newton_atol": 1e-9, "newton_rtol": 1e-12},
                           mission={"segment_length_s": 100.0})
    prob, case = solved_mission(data)
    final = f"traj.{case.segments[-1].name}.timeseries.fuel_used_engine"
    of = [final, "limits.T_fuel_feed.max", "exergy.X_des_total"]
    wrt = [f"pre_mission.design.hx{i}_{v}" for i in HX_IDS for v in ("s", "L")]
    assert sum(prob.get_val(w).size for w in wrt) == 18
    # a 5e-4 relative central step: the FTMS exchangers move the fuel by ~1e-10 of itself
    # per 1e-6 step, below the solver noise; the truncation error grows as step**2, largest
    # in the exergy total (curvature of the IPP generator's smooth rating cap): measured
    # 6.5e-5, 1.6e-5 and 4.1e-6 of d X_des_total / d L_1 at 2e-3, 1e-3 and 5e-4
    data = prob.check_totals(of=of, wrt=wrt, method="fd", form="central", step=5e-4,
                             step_calc="rel_avg", out_stream=None)
    for key, d in data.items():
        fd = d["J_fd"][0] if isinstance(d["J_fd"], list) else d["J_fd"]
        a, f = np.atleast_2d(d.get("J_fwd", d.get("J_rev")))[-1], np.atleast_2d(fd)[-1]
        assert np.max(np.abs(a - f)) < 1e-5 * np.max(np.abs(f)), key


@pytest.mark.slow
@pytest.mark.parametrize("name", ["baseline", "integrated"])
def test_full_mission_cases(name, tmp_path):
    """Both 12-segment cases from their case files; the baseline is the calibration case
    (the original model's fuel with its original exchangers: 11,036 kg +/- 5 % in total,
    split about 10,753 kg engines and 283 kg IPP: 5 % and 10 % here)."""
    summary = run_case(cases_dir() / f"{name}.toml", out=tmp_path)
    if name == "baseline":
        assert abs(summary["fuel_total_kg"] - 11036.0) < 0.05 * 11036.0
        assert abs(summary["fuel_engine_kg"] - 10753.0) < 0.05 * 10753.0
        assert abs(summary["fuel_ipp_kg"] - 283.0) < 0.10 * 283.0
    assert summary["max_K"]["fuel_tank"] < 332.0
    assert summary["max_K"]["IPP_TIT"] < summary["limits_K"]["IPP_TIT"]
    assert summary["ipp_max_speed_rpm"] < summary["ipp_speed_limit_rpm"]
    assert summary["min_entropy_generation_W_per_K"] > 0.0
    # exergy over the whole mission: every subsystem, exchanger and the wake generate
    # entropy at every node (min above); PS and AVS dominate, APTMS + FTMS a few percent
    share = summary["exergy_share_of_total"]
    assert share["PS"] + share["AVS"] > 0.5
    assert 0.0 < share["APTMS"] + share["FTMS"] < 0.05
    assert summary["exergy_GJ"]["fuel_in"] > summary["exergy_destroyed_GJ"]["total"]


def test_segment_ode_solves_once_per_point(short_mission):
    # the settle and the BDF march ask for the Jacobian where they have just evaluated the
    # rates: the model is solved once there, and the Jacobian is the one a fresh solve gives
    from t2t_mdao.mission.initial import SegmentODE, mission_states
    from t2t_mdao.mission.problem import _thermal_start

    prob, case = short_mission
    static, x0, _ = _thermal_start(prob, case, prob.thermal)
    states = mission_states(prob.thermal)
    x = np.concatenate([np.broadcast_to(np.asarray(x0[n], dtype=float),
                                        (int(np.prod(i["shape"])),)).ravel()
                        for n, i in states.items()])
    args = (case, prob.thermal, prob.engine_builder, case.segments[0], states, static)
    ode = SegmentODE(*args)
    f = ode.rates(0.0, x)
    J = ode.jacobian(0.0, x)
    assert ode.evaluations == 1
    x2 = x.copy()
    x2[-1] += 0.5  # an exchanger temperature, K
    ode.rates(0.0, x2)
    assert ode.evaluations == 2
    fresh = SegmentODE(*args)
    J_fresh = fresh.jacobian(0.0, x)
    assert fresh.evaluations == 1
    # the fresh problem converges its loops from other starting values: to their tolerance
    scale = np.max(np.abs(J_fresh))
    assert np.max(np.abs(J - J_fresh)) <= 1e-6 * scale
    assert np.allclose(fresh.rates(0.0, x), f, rtol=1e-6, atol=1e-9 * np.max(np.abs(f)))


def test_the_summary_reports_each_sides_highest_outlet_mach_number(short_mission):
    # the multi-node exchangers' choking margin over the mission (summary.json, hx block):
    # positive on every air side, 0 on the liquid ones; the lumped model has none
    from t2t_mdao.studies.run import hx_summary

    prob, case = short_mission
    hx = hx_summary(prob, case)
    # the design's range flags (both models): the shipped optima have alpha = s/h below the
    # data's 0.134 on HX 1's air side (0.83 mm channels, 10.6 mm fins)
    assert "cold alpha" in hx["1"]["outside_correlation_range"]
    if case.data["hx"]["model"] == "original_lumped":
        assert all("mach_out_max_cold" not in r for r in hx.values())
        return
    for hx_id in HX_IDS:
        for x, side in enumerate(("cold", "hot")):
            gas = prob.thermal.fluids[hx_id][x] == "air"
            mach = hx[hx_id][f"mach_out_max_{side}"]
            assert (0.0 < mach < 5.0) if gas else mach == 0.0, (hx_id, side, mach)


def test_engineering_physics_mission_leaves_at_ambient_through_limited_fans():
    # the first two segments of cases/integrated_engineering.toml (the sizing case's
    # hx_sizing.physics = "engineering"): compressible header-to-header drops; each
    # cooling-air fan raises its stream to what leaves the core at ambient pressure (the
    # balance converged with the phase: within the 100 Pa smoothing of its max), its
    # pressure ratio and the outlet Mach numbers reported and limited (limits.<name>.max);
    # the second phase starts from the first one's end (every ODE output seeded: its first
    # evaluation does not choke); every second law held
    from t2t_mdao.studies.run import mission_summary

    prob, case = solved_mission(short_case_data("integrated_engineering.toml"))
    assert prob.thermal.physics == "engineering"
    for seg in case.segments:
        ode = f"traj.phases.{seg.name}.rhs_disc"
        P_amb = prob.get_val(f"{ode}.P_amb", units="Pa")
        for hx_id in ("1", "2", "3", "5"):
            P_hx = prob.get_val(f"{ode}.hx{hx_id}_fan.P_hx", units="Pa")[:, 0]
            P_src = prob.get_val(f"{ode}.hx{hx_id}_fan.P_port", units="Pa")[:, 0]
            dP = prob.get_val(f"{ode}.hx{hx_id}.dP", units="Pa")[:, 0]
            pr = prob.get_val(f"{ode}.hx{hx_id}_fan_pr")
            boosted = pr > 1.01
            # the smooth max puts the exit above ambient by at most w**2 / (4 x), w = 100 Pa,
            # x the fan's rise (0.5 Pa for the Newton tolerance)
            rise = (P_hx - P_src)[boosted]
            assert np.all(np.abs(P_hx - dP - P_amb)[boosted] < 100.0**2 / (4.0 * rise) + 0.5), \
                hx_id
            assert np.all(P_hx - dP >= P_amb - 1.0), hx_id
            assert np.max(np.abs(pr - P_hx / P_src)) < 1e-9, hx_id
            mach = prob.get_val(f"{ode}.hx{hx_id}.mach_out")
            assert np.all((mach[:, 0] > 0.0) & (mach[:, 0] < 1.0)), hx_id
        for hx_id in HX_IDS:
            assert np.all(prob.get_val(f"{ode}.hx{hx_id}.Sgen") >= 0.0), hx_id
    summary = mission_summary(prob, case, 0.0)
    assert summary["fan_pressure_ratio_limit"] == 1.3 and summary["mach_out_limit"] == 0.5
    for hx_id in ("1", "2", "3", "5"):
        # the KS maximum bounds the largest node from above, by at most ln(nodes)/200
        top = float(prob.get_val(f"limits.hx{hx_id}_fan_pr.max")[0])
        peak = summary["hx"][hx_id]["fan_pressure_ratio_max"]
        assert peak <= top <= peak + np.log(summary["nodes"]) / 200.0, hx_id
