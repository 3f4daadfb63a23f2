"""Benchmark of the transient exchanger ODE and of the single-HX dymos phase.

    python benchmarks/hx_transient.py [--num-nodes 64] [--repeat 20] [--hx 1]

Figures printed:

* the exchanger ODE (``TransientOSFHX``, HX 1 geometry of the global sizing) at
  ``num_nodes`` time nodes for 1, 5, 10 and 20 axial nodes: one evaluation
  (``run_model``), one evaluation of all partials (``run_linearize``), their sum, and the
  number of states; the same for a two-liquid exchanger (HX 4: both sides dynamic) and
  the lumped model as references;
* the single-HX study phase (GaussLobatto order 3, 30 segments, solve_segments='forward',
  Newton): setup, the phase solve (``run_model``) and the BDF re-integration.
"""

import argparse
import time
import warnings

warnings.filterwarnings("ignore")

import numpy as np  # noqa: E402
import openmdao.api as om  # noqa: E402

from t2t_mdao.components.hx.lumped import LumpedHX  # noqa: E402
from t2t_mdao.components.hx.transient import TransientOSFHX, transient_hx_steady_state  # noqa: E402
from t2t_mdao.config.data import read_design_points  # noqa: E402
from t2t_mdao.studies.hx_transient import build_single_hx_problem, global_sizing_geometry  # noqa: E402


def _timeit(fn, repeat):
    fn()
    t0 = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t0) / repeat


def _ode_problem(comp, geometry, dp, nn, states):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("hx", comp, promotes=["*"])
    prob.setup()
    for name in comp.static_inputs():
        prob.set_val(name, geometry[name])
    rng = np.random.default_rng(0)
    prob.set_val("T_in", np.tile(dp.T_in, (nn, 1)))
    prob.set_val("mdot", np.tile(dp.mdot, (nn, 1)) * rng.uniform(0.9, 1.1, (nn, 2)))
    for name, val in states.items():
        prob.set_val(name, np.tile(val, (nn, 1)) + rng.uniform(-0.5, 0.5, (nn, val.size)))
    prob.final_setup()
    return prob


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--num-nodes", type=int, default=64, help="time nodes of the ODE")
    ap.add_argument("--repeat", type=int, default=20, help="timed repetitions")
    ap.add_argument("--hx", default="1", help="exchanger of the phase benchmark")
    args = ap.parse_args()
    nn = args.num_nodes
    points = read_design_points()
    geoms = {hx: global_sizing_geometry(hx)[2] for hx in sorted({"1", "4", args.hx})}
    print(f"exchanger ODE, {nn} time nodes (ms per call; {args.repeat} repetitions)")
    print(f"{'model':<28} {'n_axial':>7} {'states':>7} {'run_model':>10} {'partials':>10} "
          f"{'sum':>8} {'per node us':>12}")
    for hx, label in (("1", "transient HX1 (air | PAO)"), ("4", "transient HX4 (PAO | JP-8)")):
        dp = points[hx]
        for n in (1, 5, 10, 20):
            comp = TransientOSFHX(num_nodes=nn, n_axial=n, fluids=dp.fluids)
            ss = transient_hx_steady_state(geoms[hx], dp.T_in, dp.mdot, dp.P, n_axial=n,
                                           fluids=dp.fluids)
            prob = _ode_problem(comp, geoms[hx], dp, nn, ss)
            t_run = _timeit(prob.run_model, args.repeat)
            t_lin = _timeit(prob.model.run_linearize, args.repeat)
            n_states = sum(v.size for v in ss.values())
            print(f"{label:<28} {n:>7d} {n_states:>7d} {t_run * 1e3:>10.3f} {t_lin * 1e3:>10.3f} "
                  f"{(t_run + t_lin) * 1e3:>8.3f} {(t_run + t_lin) / nn * 1e6:>12.1f}")
    dp = points["1"]
    geom = dict(geoms["1"])
    comp = LumpedHX(num_nodes=nn, fluids=dp.fluids)
    prob = _ode_problem(comp, geom, dp, nn, {"T_wall": np.array([300.0]),
                                             "T_cold": np.array([300.0]),
                                             "T_hot": np.array([305.0])})
    t_run = _timeit(prob.run_model, args.repeat)
    t_lin = _timeit(prob.model.run_linearize, args.repeat)
    print(f"{'lumped HX1 (docs/model.md §7.9)':<28} {1:>7d} {3:>7d} {t_run * 1e3:>10.3f} "
          f"{t_lin * 1e3:>10.3f} {(t_run + t_lin) * 1e3:>8.3f} {(t_run + t_lin) / nn * 1e6:>12.1f}")

    print(f"\nsingle-HX phase, HX {args.hx}, GaussLobatto order 3, 30 segments of 20 s")
    print(f"{'n_axial':>7} {'setup s':>8} {'solve s':>8} {'simulate s':>11}")
    for n in (5, 10, 20):
        t0 = time.perf_counter()
        prob, info = build_single_hx_problem(points[args.hx], geoms[args.hx], n_axial=n,
                                             num_segments=30)
        prob.final_setup()
        t_setup = time.perf_counter() - t0
        t0 = time.perf_counter()
        prob.run_model()
        t_solve = time.perf_counter() - t0
        t0 = time.perf_counter()
        info["traj"].simulate()
        t_sim = time.perf_counter() - t0
        print(f"{n:>7d} {t_setup:>8.2f} {t_solve:>8.2f} {t_sim:>11.2f}")


if __name__ == "__main__":
    main()
