"""Benchmark of the per-HX sizing study: prints wall times and model evaluations.

    python benchmarks/hx_sizing.py [--fin-efficiency fixed|variable]

Figures printed: one sizing evaluation (run_model) and one total-derivative evaluation
(compute_totals of mass and dP with respect to the 11 variables); then, per exchanger,
one local and one global optimization with their model and gradient evaluations. The
baseline for ratios is the local optimization of the same exchanger in the same run.
"""

import argparse
import tempfile
import time
import warnings
from pathlib import Path

warnings.filterwarnings("ignore")

from t2t_mdao.config.sizing_case import load_sizing_case  # noqa: E402
from t2t_mdao.studies.hx_sizing import build_hx_sizing_problem, run_global, run_local  # noqa: E402


def _timeit(fn, n):
    fn()
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fin-efficiency", default="fixed", choices=("fixed", "variable"))
    args = ap.parse_args()
    points, bounds, settings = load_sizing_case()
    settings.fin_efficiency = args.fin_efficiency
    prob = build_hx_sizing_problem(points["1"], settings, bounds)
    prob.setup()
    prob.final_setup()
    t_eval = _timeit(prob.run_model, 200)
    t_grad = _timeit(lambda: prob.compute_totals(), 200)
    print(f"fin efficiency: {args.fin_efficiency}")
    print(f"one sizing evaluation (run_model):        {t_eval * 1e3:8.3f} ms")
    print(f"one total derivative (11 dv, 3 responses): {t_grad * 1e3:8.3f} ms")
    print(f"{'HX':>3} {'method':<7} {'mass kg':>10} {'wall s':>8} {'model evals':>12} "
          f"{'grad evals':>11} {'x local time':>13}")
    with tempfile.TemporaryDirectory() as tmp:
        for hx_id, dp in points.items():
            loc = run_local(dp, bounds, settings, Path(tmp) / f"l{hx_id}.sql")
            glob = run_global(dp, bounds, settings, Path(tmp) / f"g{hx_id}.sql")
            for name, r in (("local", loc), ("global", glob)):
                print(f"{hx_id:>3} {name:<7} {r['mass_kg']:>10.4f} {r['wall_s']:>8.3f} "
                      f"{r['model_evaluations']:>12d} {r['gradient_evaluations']:>11d} "
                      f"{r['wall_s'] / loc['wall_s']:>13.1f}")


if __name__ == "__main__":
    main()
