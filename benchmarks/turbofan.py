"""Benchmark of the propulsion component: wall time of compute and compute_partials.

    python benchmarks/turbofan.py [--nodes 500] [--repeat 20]

Prints, for ``num_nodes`` nodes over the mission envelope (0-12 km, Mach 0-0.85, thrust from
below idle to above maximum, bleeds, offtake, fuel temperature):

* cold: the first evaluation (nested Newton from the design-scaled guess);
* warm, thrust only: ``thrust_req`` changes by ~1 % between calls (a Newton iteration of the
  mission with prescribed altitude and Mach; maximum and idle points are reused);
* warm, all inputs: every input changes by ~0.5-1 % between calls;
* repeated: the same inputs (compute_partials after compute is a cache hit);

for the component with and without the maximum/idle points (option ``limits``).

Each figure is ``run_model`` (compute: the solves and the exact partials, which are cached)
plus ``model.run_linearize()`` (compute_partials: copying 440 sparse diagonal blocks), per
call.
"""

import argparse
import time
import warnings

import numpy as np

warnings.filterwarnings("ignore")

import openmdao.api as om  # noqa: E402

from t2t_mdao.components.propulsion.turbofan import INPUT_NAMES, Turbofan, design_turbofan  # noqa: E402,F401


def envelope(n, seed=0):
    rng = np.random.default_rng(seed)
    h = rng.uniform(0.0, 12000.0, n)
    T = np.where(h < 11000.0, 288.15 - 0.0065 * h, 216.65)
    P = np.where(h < 11000.0, 101325.0 * (T / 288.15) ** 5.25588,
                 22632.06 * np.exp(-9.80665 / (287.053 * 216.65) * (h - 11000.0)))
    return dict(T_amb=T, P_amb=P, mach=rng.uniform(0.0, 0.85, n),
                thrust_req=rng.uniform(0.0, 70e3, n) * P / 101325.0 + 2e3,
                W_bleed_fan=rng.uniform(0.0, 2.0, n), W_bleed_hpc=rng.uniform(0.0, 0.6, n),
                P_offtake=rng.uniform(0.0, 2e5, n), T_fuel=rng.uniform(280.0, 330.0, n))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=500)
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args()
    design_turbofan()
    for limits in (True, False):
        bench(args.nodes, args.repeat, limits)


def bench(nn, rep, limits):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("engine", Turbofan(num_nodes=nn, limits=limits), promotes=["*"])
    prob.setup()
    u = envelope(nn)

    def call(values):
        for k, v in values.items():
            prob.set_val(k, v)
        t0 = time.perf_counter()
        prob.run_model()
        t1 = time.perf_counter()
        prob.model.run_linearize()
        return t1 - t0, time.perf_counter() - t1

    tc, tp = call(u)
    print(f"{nn} nodes, limits={limits} (" + ("maximum, idle and delivered points)" if limits
                                               else "delivered point only)"))
    print(f"{'cold (first call)':<24} compute {tc * 1e3:8.1f} ms   partials {tp * 1e3:6.1f} ms")
    rng = np.random.default_rng(1)
    for label, keys, scale in (("warm, thrust only", ("thrust_req",), 0.01),
                               ("warm, all inputs", INPUT_NAMES, 0.005),
                               ("repeated inputs", (), 0.0)):
        times = []
        for _ in range(rep):
            for k in keys:
                u[k] = u[k] * (1.0 + scale * rng.uniform(-1.0, 1.0, nn))
            u["mach"] = np.clip(u["mach"], 0.0, 0.9)
            times.append(call(u))
        tc, tp = np.median(np.array(times), axis=0)
        print(f"{label:<24} compute {tc * 1e3:8.1f} ms   partials {tp * 1e3:6.1f} ms   "
              f"total {1e3 * (tc + tp):8.1f} ms (median of {rep})")


if __name__ == "__main__":
    main()
