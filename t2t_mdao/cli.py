"""The ``t2t`` command line.

Exit status: 0 on success; 2 for a user error (bad case file, unknown HX id, out-of-bounds
value, infeasible duty, missing file, a mission the model cannot fly), with a one-line
message naming the field and the allowed range and no traceback; 130/143 when stopped by
SIGINT/SIGTERM; 1 for a model that found no solution or an internal failure (one line, the
traceback in a log).
"""

import argparse
import os
import signal
import sys
import time
import warnings
from pathlib import Path

from t2t_mdao.errors import UserInputError


class _Parser(argparse.ArgumentParser):
    """Argument parser whose errors are one line and exit with status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _on_rank_0(study):
    """Run ``study()``; under MPI only rank 0 reports a user error (one line, not one per
    rank): the other ranks exit with its status silently."""
    from t2t_mdao.studies.parallel import world_rank

    try:
        return study()
    except UserInputError:
        if world_rank() > 0:
            raise SystemExit(2) from None
        raise


def _cmd_size_hx(args):
    from t2t_mdao.studies.hx_sizing import size_hx
    from t2t_mdao.studies.parallel import world_rank

    t0 = time.perf_counter()
    _on_rank_0(lambda: size_hx(hx=args.hx, method=args.method,
                               fin_efficiency=args.fin_efficiency, case=args.case, out=args.out,
                               seed=args.seed, optimizer=args.optimizer, verbose=True))
    if world_rank() == 0:
        print(f"done in {time.perf_counter() - t0:.1f} s", flush=True)


def _cmd_run(args):
    from t2t_mdao.studies.run import run_case

    summary = run_case(args.case, out=args.out, verbose=True)
    print(format_summary(summary), flush=True)


def _cmd_optimize(args):
    from t2t_mdao.studies.optimize import optimize_case, optimize_multistart

    kwargs = dict(objective=args.objective, out=args.out, maxiter=args.maxiter,
                  optimizer=args.optimizer, verbose=True)
    if args.start is not None and "," in args.start:  # a multistart, on MPI ranks if launched so
        res = _on_rank_0(lambda: optimize_multistart(
            args.case, starts=[s.strip() for s in args.start.split(",")], **kwargs))
        if res is None:  # another rank than 0: rank 0 reports
            return
    else:
        res = optimize_case(args.case, start=args.start, **kwargs)
    print(format_optimization(res), flush=True)


def format_optimization(res):
    """A few lines of an optimization result for the terminal."""
    return "\n".join([
        f"optimization ({res['objective']}, start {res['start']}, {res['driver']}): "
        f"{'converged' if res['success'] else 'NOT converged'} - {res['message']}",
        f"  objective {res['initial']:.6g} -> {res['final']:.6g} {res['objective_units']} "
        f"({res['improvement_percent']:.3f} %)",
        f"  {res['iterations']} iterations, {res['model_evaluations']} model and "
        f"{res['gradient_evaluations']} gradient evaluations ({res['failed_evaluations']} "
        f"failed), max constraint violation {res['max_constraint_violation']:.2e}, "
        f"{res['wall_s']:.1f} s"])


def _cmd_report(args):
    from t2t_mdao.post.reports import rebuild_report

    plots = rebuild_report(args.dir)
    print(f"rebuilt report.html and {len(plots)} plots in {args.dir}", flush=True)


def _cmd_compare(args):
    from t2t_mdao.post.compare import compare_runs, format_comparison

    print(format_comparison(compare_runs(args.dirs, out=args.out)), flush=True)


def _cmd_doe(args):
    from t2t_mdao.studies.doe import run_doe

    _on_rank_0(lambda: run_doe(args.case, out=args.out, verbose=True))


def format_summary(summary):
    """A few lines of a mission summary for the terminal."""
    lines = [
        f"case {summary['case']} ({summary['hx_model']}): {summary['mission_duration_s']:.0f} s "
        f"mission, solved in {summary['wall_s']:.1f} s",
        f"  fuel total {summary['fuel_total_kg']:.1f} kg (engines {summary['fuel_engine_kg']:.1f}"
        f", IPP {summary['fuel_ipp_kg']:.1f})",
        f"  max thrust shortfall {summary['thrust_shortfall_max_N']:.1f} N",
    ]
    if "max_K" in summary:
        lines.append("  max temperatures: " + ", ".join(f"{k} {v:.1f} K"
                                                         for k, v in summary["max_K"].items()))
    if "exergy_destroyed_GJ" in summary:
        lines.append("  exergy destroyed: " + ", ".join(
            f"{k} {v:.2f} GJ" for k, v in summary["exergy_destroyed_GJ"].items()))
    return "\n".join(lines)


def build_parser():
    """The ``t2t`` argument parser (one sub-command per study)."""
    parser = _Parser(prog="t2t", description="Tip-to-tail aircraft energy and thermal MDAO.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    #: the sub-commands' parsers, by name
    parser.commands = sub.choices

    p = sub.add_parser("size-hx", help="per-HX minimum-mass sizing (local and global)",
                       description="Minimum-mass sizing of the heat exchangers at their design "
                                   "points (docs/model.md §9).")
    p.add_argument("--hx", default="all", help="exchanger id or 'all' (default all)")
    p.add_argument("--method", default="both", choices=("local", "global", "both"),
                   help="local SLSQP from the start point, global DOE + multistart, or both")
    p.add_argument("--fin-efficiency", default=None, choices=("fixed", "variable", "both"),
                   help="fixed eta_0 or straight-fin efficiency (default: the case file's)")
    p.add_argument("--case", default=None,
                   help="sizing case file (default: the shipped cases/hx_sizing.toml)")
    p.add_argument("--seed", type=int, default=None, help="DOE seed of the global method")
    p.add_argument("--optimizer", default=None, choices=("slsqp", "ipopt"),
                   help="gradient optimizer of the local searches: SciPy SLSQP or IPOPT "
                        "(pyOptSparse's, else cyipopt's: pip install \"t2t-mdao[ipopt]\"); "
                        "default: pyOptSparse's best when installed, else SLSQP")
    p.add_argument("--out", default=None, help="output folder (default reports/hx_<hx>/)")
    p.set_defaults(func=_cmd_size_hx)

    p = sub.add_parser("run", help="one mission simulation of a case",
                       description="Fly the 12-segment mission of a case file and write "
                                   "summary.json, n2.html, cases.sql, plots and report.html.")
    p.add_argument("case", help="mission case file (TOML), e.g. cases/integrated.toml")
    p.add_argument("--out", default=None, help="output folder (default reports/<case name>/)")
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("optimize", help="mission-integrated optimization of the six exchangers",
                       description="Minimize the mission fuel or the total exergy destroyed "
                                   "over the 18 HX design variables (docs/model.md §10.2); writes "
                                   "what `t2t run` writes at the optimum plus optimization.json, "
                                   "driver_cases.sql and convergence.png.")
    p.add_argument("case", help="thermal mission case file, e.g. cases/optimize_fuel.toml")
    p.add_argument("--objective", default=None, choices=("fuel", "exergy"),
                   help="what to minimize (default: the case's optimize.objective)")
    p.add_argument("--start", default=None,
                   help="start point: individual or center (default: the case's "
                        "optimize.start), or several separated by commas, e.g. "
                        "individual,center: a multistart, the best kept (on MPI ranks under "
                        "mpiexec)")
    p.add_argument("--maxiter", type=int, default=None, help="optimizer iterations")
    p.add_argument("--optimizer", default=None, choices=("slsqp", "ipopt"),
                   help="SciPy SLSQP with back-off or IPOPT (pyOptSparse's, else cyipopt's: "
                        "pip install \"t2t-mdao[ipopt]\"); default: the case's "
                        "optimize.optimizer")
    p.add_argument("--out", default=None,
                   help="output folder (default reports/<case name>_optimized/)")
    p.set_defaults(func=_cmd_optimize)

    p = sub.add_parser("report", help="rebuild plots and report.html from a run's recorder")
    p.add_argument("dir", help="a folder written by `t2t run` or `t2t optimize`")
    p.set_defaults(func=_cmd_report)

    p = sub.add_parser("compare", help="side-by-side tables of several runs",
                       description="Fuel split, exergy destroyed by subsystem and HX sizes of "
                                   "several run folders side by side.")
    p.add_argument("dirs", nargs="+", help="folders written by `t2t run` or `t2t optimize`")
    p.add_argument("--out", default=None,
                   help="also write comparison.json and comparison.html to this folder")
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("doe", help="design of experiments over a case's parameters",
                       description="Fly the points of the [doe] section of a mission case (full "
                                   "factorial, Latin hypercube or a CSV of points), each a "
                                   "whole mission, and write doe.csv, doe.sql, doe.json, plots, "
                                   "a surrogate's hold-out check and report.html (docs/doe.md). "
                                   "Under `mpiexec -n N` the points are "
                                   "shared by the N ranks.")
    p.add_argument("case", help="mission case file with a [doe] section, e.g. "
                                "cases/doe_mission.toml")
    p.add_argument("--out", default=None, help="output folder (default reports/<case name>_doe/)")
    p.set_defaults(func=_cmd_doe)
    return parser


def _one_line(exc):
    """An exception's message on one line."""
    return " ".join(str(exc).split()) or type(exc).__name__


def _kept(exc):
    """Where a failed run's partial results were kept, for the message (or "")."""
    folder = getattr(exc, "failed_folder", None)
    return f" (partial results and error.log in {folder})" if folder is not None else ""


def _error_log(command, exc):
    """Write the traceback of an internal error to a log file; return where it is, as the
    message says it."""
    import tempfile
    import traceback

    folder = getattr(exc, "failed_folder", None)
    if folder is not None:
        return f"traceback in {folder / 'error.log'}"  # RunFolder wrote it
    path = Path(tempfile.gettempdir()) / (f"t2t-{command}-{time.strftime('%Y%m%d-%H%M%S')}-"
                                          f"{os.getpid()}.log")
    try:
        path.write_text("".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))
    except OSError as err:  # still one line: say why there is no log
        return f"no traceback log: {path}: {err.strerror}"
    return f"traceback in {path}"


def main(argv=None):
    """Entry point of the ``t2t`` console script.

    Every failure ends in one line on stderr: a user error (exit 2) names the field; an
    interrupt by SIGINT or SIGTERM (exit 130 or 143) and a model that found no solution
    (exit 1) say where the partial results are; an internal error (exit 1) gives the path of
    a log with its traceback. An interrupted or failed run leaves the results of the
    run before it as they were (:class:`~t2t_mdao.output.RunFolder`).
    """
    parser = build_parser()
    args, extra = parser.parse_known_args(argv)
    if extra:  # said by the sub-command's parser, whose usage line it is
        parser.commands[args.command].error(f"unrecognized arguments: {' '.join(extra)}")
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    prefix = f"t2t {args.command}"
    from openmdao.core.analysis_error import AnalysisError

    from t2t_mdao.output import stop_on_signals

    try:
        with stop_on_signals():
            args.func(args)
    except UserInputError as exc:
        print(f"{prefix}: error: {_one_line(exc)}{_kept(exc)}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt as exc:
        code = getattr(exc, "exit_code", 128 + signal.SIGINT)
        print(f"{prefix}: interrupted by {signal.Signals(code - 128).name}; earlier results "
              f"left as they were{_kept(exc)}", file=sys.stderr)
        return code
    except AnalysisError as exc:
        # a model or solver that found no physical solution: one line, status 1
        print(f"{prefix}: analysis failed: {_one_line(exc)}{_kept(exc)}", file=sys.stderr)
        return 1
    except Exception as exc:  # an internal failure: its traceback goes to a log
        log = _error_log(args.command, exc)
        print(f"{prefix}: internal error: {type(exc).__name__}: {_one_line(exc)} ({log})",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
