"""How the cost of a mission grows with its grid: collocation segment length and axial
exchanger nodes.

    python benchmarks/scaling.py [CASE.toml] [--segments 3] [--lengths 100 50 25]
                                 [--axial 5 10 20]

Each row flies the case (default ``cases/integrated.toml``) over its first ``--segments``
profile segments (``mission.segments``; 0 for the whole mission) on one grid: the
segment lengths at the case's axial nodes, then the axial node counts at 50 s segments.
Printed per row: the ODE nodes of every phase together, setup, seeding and solve seconds,
Newton iterations, and the solve's seconds and size against the first row of its table.
Linear growth is a solve ratio no larger than the size ratio (the nodes for the segment
lengths, the nodes times the axial count for the exchangers).
"""

import argparse
import time
import warnings
from pathlib import Path

warnings.filterwarnings("ignore")

from t2t_mdao.config.data import cases_dir  # noqa: E402
from t2t_mdao.config.mission_case import load_mission_case, read_case_file  # noqa: E402
from t2t_mdao.mission.ode import phase_grids  # noqa: E402
from t2t_mdao.mission.problem import build_mission_problem, initialize_mission  # noqa: E402
from t2t_mdao.studies.run import FloatingPointCounter  # noqa: E402


def fly(path, segments, segment_length_s, n_axial=None):
    """Set up, seed and solve one grid (``n_axial`` None: the case's); return its figures."""
    data = read_case_file(path)
    data["mission"].update(segments=segments, segment_length_s=segment_length_s)
    if n_axial is not None:
        data.setdefault("thermal", {})["n_axial"] = n_axial
    case = load_mission_case(data)
    nodes = sum(g.num_nodes for g in phase_grids(case))
    with FloatingPointCounter():
        t0 = time.perf_counter()
        prob = build_mission_problem(case)
        prob.setup()
        prob.final_setup()
        t1 = time.perf_counter()
        initialize_mission(prob, case)
        t2 = time.perf_counter()
        prob.run_model()
        t3 = time.perf_counter()
    return {"nodes": nodes, "n_axial": case.data.get("thermal", {}).get("n_axial", 1),
            "setup": t1 - t0,
            "seeding": t2 - t1, "solve": t3 - t2,
            "newton": prob.solve_log.summary()["newton_iterations"]}


def table(title, label, rows, size):
    print(title)
    print(f"  {label:>10s} {'nodes':>6s} {'setup s':>8s} {'seed s':>7s} {'solve s':>8s} "
          f"{'Newton':>6s} {'solve x':>8s} {'size x':>7s}")
    base = rows[0][1]
    for value, r in rows:
        print(f"  {value:>10} {r['nodes']:6d} {r['setup']:8.1f} {r['seeding']:7.1f} "
              f"{r['solve']:8.1f} {r['newton']:6d} {r['solve'] / base['solve']:8.2f} "
              f"{size(r) / size(base):7.2f}", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", nargs="?", default=str(cases_dir() / "integrated.toml"))
    ap.add_argument("--segments", type=int, default=3,
                    help="first profile segments to fly (0: the whole mission)")
    ap.add_argument("--lengths", type=float, nargs="*", default=[100.0, 50.0, 25.0],
                    help="collocation segment lengths, s (none: no such table)")
    ap.add_argument("--axial", type=int, nargs="*", default=[5, 10, 20],
                    help="axial nodes of each transient exchanger (none: no such table)")
    args = ap.parse_args()
    path = Path(args.case)
    print(f"{path.name}, first {args.segments or 'all'} segments")
    if args.lengths:
        rows = [(f"{length:g} s", fly(path, args.segments, length))
                for length in args.lengths]
        table("collocation segment length", "segment", rows, lambda r: r["nodes"])
    if args.axial:
        rows = [(n, fly(path, args.segments, 50.0, n_axial=n))
                for n in args.axial]
        table("axial exchanger nodes (50 s segments)", "n_axial", rows,
              lambda r: r["nodes"] * r["n_axial"])


if __name__ == "__main__":
    main()
