"""Per-HX minimum-mass sizing studies (docs/model.md §9): local and global methods.

Problem, per exchanger: minimize the core mass over the five fin dimensions of both sides
and the core length (11 variables) subject to ``1 Pa <= dP <= 30 kPa`` on both sides, at the
exchanger's design point; with ``physics = "engineering"`` also the core-outlet Mach number
of each gas side below ``mach_max``, and with ``correlation_range = "constrain"`` the fin
ratios and Reynolds numbers of both sides inside the Manglik-Bergles data range
(:func:`sizing_constraints`).

* **local**: one gradient-based optimization (SciPy SLSQP, or pyOptSparse IPOPT/SNOPT when
  installed) from the start point of the bounds table: the analogue of the original's
  MATLAB fmincon.
* **global**: a space-filling Latin-hypercube DOE over the 11 variables (OpenMDAO's
  ``LatinHypercubeGenerator``), every sample evaluated with the model, then the same
  gradient optimizer started from the best distinct samples (best feasible first, then the
  least infeasible), keeping the best feasible optimum. Analytic derivatives make every
  start cheap, so many basins are explored at the cost of a few hundred model runs.

Every run records to its own SQLite file (DOE samples as problem cases named ``doe_<i>``,
optimizer iterations under ``start_<k>`` / ``local`` prefixes) readable with
``om.CaseReader``, and writes an N2 diagram of its problem.
"""

import contextlib
import io
import time
from dataclasses import replace

import numpy as np
import openmdao.api as om

from t2t_mdao.components.constants import SIDES
from t2t_mdao.components.hx.geometry import FIN_DIMENSIONS
from t2t_mdao.components.hx.osf_correlations import MB_RANGE, correlation_range_flags
from t2t_mdao.components.hx.sizing import FIN_EFFICIENCY_MODES, HXSizing
from t2t_mdao.components.properties.fluids import get_fluid
from t2t_mdao.config.data import SIZING_VARIABLES, read_bounds
from t2t_mdao.config.sizing_case import SizingSettings, load_sizing_case
from t2t_mdao.errors import UserInputError
from t2t_mdao.output import Recorder, RunFolder, ScratchFile, atomic_write_json
from t2t_mdao.post.convergence import max_violation
from t2t_mdao.studies.drivers import make_optimizer_driver, resolve_optimizer
from t2t_mdao.studies.parallel import deal, gather, mpi_world, staging, world_rank

METHODS = ("local", "global")


def build_hx_sizing_problem(dp, settings=None, bounds=None, name=None):
    """Return an unconfigured ``om.Problem`` sizing one exchanger (no driver, not set up).

    The model holds :class:`~t2t_mdao.components.hx.sizing.HXSizing` with the design point
    and start geometry as input defaults; design variables (the 11 sizing variables, fin
    dimensions in mm and ``L`` in m), the objective (``m_hx``) and the ``dP`` constraints
    are declared, so that users can add any driver and call ``setup``.

    Each further operating condition of the design point (``dp.conditions``,
    ``[hx_sizing.conditions]``) adds a subsystem ``at_<condition>``: the same fins and
    length rated (``HXSizing(rating=True)``) on the stack the design point sized (its
    ``ln_X``), with that condition's inlets, flows, pressures and duty as the inputs
    ``T_in_<condition>``, ``mdot_<condition>``, ``P_<condition>``, ``Q_<condition>``, and the
    constraints of :func:`sizing_constraints` on its outputs plus ``duty_margin >= 0`` (the
    core delivers the condition's duty).

    Parameters
    ----------
    dp : DesignPoint
    settings : SizingSettings, optional
    bounds : SizingBounds, optional
        The shipped bounds table by default.
    name : str, optional
        Problem name (used in N2 titles and recorder metadata).
    """
    settings = settings or SizingSettings()
    bounds = bounds or read_bounds()
    prob = om.Problem(name=_unique_name(name or f"hx_{dp.id}_sizing"), reports=False)
    prob.model.add_subsystem(
        "hx", HXSizing(fluids=dp.fluids, **settings.hx_options()),
        promotes=["*"])
    m = prob.model
    m.set_input_defaults("T_in", dp.T_in, units="K")
    m.set_input_defaults("mdot", dp.mdot, units="kg/s")
    m.set_input_defaults("P", dp.P, units="Pa")
    m.set_input_defaults("Q", dp.Q, units="W")
    for var in SIZING_VARIABLES:
        lo, hi, units = bounds.lower[var], bounds.upper[var], bounds.units[var]
        shape = () if var == "L" else (2,)
        m.set_input_defaults(var, bounds.start[var] * np.ones(shape), units=units)
        m.add_design_var(var, lower=lo, upper=hi, ref0=lo, ref=hi, units=units)
    for cond in dp.conditions:
        tag = cond.condition
        m.add_subsystem(
            f"at_{tag}", HXSizing(fluids=cond.fluids, rating=True, **settings.hx_options()),
            promotes_inputs=list(SIZING_VARIABLES) + ["ln_X"]
            + [(port, f"{port}_{tag}") for port in CONDITION_PORTS])
        for port, units in CONDITION_PORTS.items():
            m.set_input_defaults(f"{port}_{tag}", getattr(cond, port), units=units)
    m.add_objective("m_hx", ref=10.0)
    for out, (lo, hi, units, idx) in sizing_constraints(dp, bounds, settings).items():
        m.add_constraint(out, lower=lo, upper=hi, ref=hi, units=units, indices=idx)
    return prob


#: The inputs of a sizing that a further operating condition sets, with their units.
CONDITION_PORTS = {"T_in": "K", "mdot": "kg/s", "P": "Pa", "Q": "W"}


def sizing_constraints(dp, bounds, settings):
    """The constraints of one exchanger's sizing: ``{output: (lower, upper, units, indices)}``.

    ``dP`` of both sides in the bounds table's window, and for a side that must leave at a
    given pressure (``dp.P_exit``: cooling air sized at a flight condition) at most its inlet
    pressure above it; with the engineering physics the core-outlet Mach number of each gas
    side at most ``settings.mach_max``; with ``correlation_range = "constrain"`` alpha,
    delta, gamma and Re of both sides inside ``MB_RANGE``.
    """
    # (load_sizing_case checked that every exit leaves a drop above the window's minimum)
    exit_limit = np.where(np.isnan(dp.P_exit), np.inf, dp.P - dp.P_exit)
    upper = bounds.dP[1] if np.all(np.isinf(exit_limit)) else np.minimum(bounds.dP[1],
                                                                          exit_limit)
    cons = {"dP": (bounds.dP[0], upper, "Pa", None)}
    if settings.physics == "engineering":
        gas = [i for i, name in enumerate(dp.fluids) if get_fluid(name).is_gas]
        if gas:
            cons["mach_out"] = (None, settings.mach_max, None, gas)
    if settings.correlation_range == "constrain":
        for name, (lo, hi) in MB_RANGE.items():
            cons[name] = (lo, hi, None, None)
    for cond in dp.conditions:
        # the rated core must deliver the condition's duty; the geometry ratios are the
        # design point's own (the same fins), so only Re is checked again
        prefix = f"at_{cond.condition}."
        cons[prefix + "duty_margin"] = (0.0, None, None, None)
        for name, limits in sizing_constraints(replace(cond, conditions=()), bounds,
                                               settings).items():
            if name in ("dP", "mach_out", "Re"):
                cons[prefix + name] = limits
    return cons


_NAMES_USED = {}


def _unique_name(name):
    """OpenMDAO problem names must be unique in a process: suffix repeats."""
    n = _NAMES_USED.get(name, 0)
    _NAMES_USED[name] = n + 1
    return name if n == 0 else f"{name}_{n}"


def _set_design(prob, design, bounds):
    for var in SIZING_VARIABLES:
        prob.set_val(var, design[var], units=bounds.units[var])


def _get_design(prob, bounds):
    return {var: np.array(prob.get_val(var, units=bounds.units[var]), dtype=float).copy()
            for var in SIZING_VARIABLES}


def _violation(values, cons):
    """Largest violation of the sizing constraints, relative to bounds above 1 (0 when feasible)."""
    return max_violation(values, {n: (lo, hi, u) for n, (lo, hi, u, _) in cons.items()})


def _design_record(design):
    out = {}
    for var in FIN_DIMENSIONS:
        for i, side in enumerate(("cold", "hot")):
            out[f"{var.replace('t_f', 'tf')}_{side}_mm"] = float(design[var][i])
    out["L_m"] = float(np.atleast_1d(design["L"])[0])
    return out


def _evaluate(prob, cons):
    """Run the model; return (mass, constraint values) or None if it raised AnalysisError.

    ``model.run_solve_nonlinear`` rather than ``prob.run_model``: the latter records every
    system's options in the recorder again at each call (a fifth of a 200-sample DOE's
    time); the cases themselves are recorded by the caller (``prob.record``)."""
    try:
        prob.model.run_solve_nonlinear()
    except om.AnalysisError:
        return None
    values = {}
    for name, (_, _, units, idx) in cons.items():
        val = np.array(prob.get_val(name, units=units), dtype=float)
        values[name] = val if idx is None else val[idx]
    return float(prob.get_val("m_hx", units="kg")[0]), values


def _rating(prob, settings, conditions=()):
    """What a sized design is, beyond its mass: range flags, Mach numbers, loss coefficients,
    and how the core serves each further operating condition (:func:`condition_rating`)."""
    vals = {name: np.array(prob.get_val(name), dtype=float) for name in MB_RANGE}
    flags = correlation_range_flags(vals)
    out = {"physics": settings.physics,
           "correlation_range": {side: {name: {"value": float(vals[name][i]),
                                               "inside": bool(flags[name][i])}
                                        for name in MB_RANGE}
                                 for i, side in enumerate(SIDES)},
           "inside_correlation_range": bool(all(np.all(f) for f in flags.values()))}
    if settings.physics == "engineering":
        for name in ("mach_out", "K_c", "K_e", "T_out"):
            val = np.array(prob.get_val(name), dtype=float)
            for i, side in enumerate(SIDES):
                out[f"{name}_{side}"] = float(val[i])
        out["core"] = core_dimensions(prob, settings.layer_pattern)
        # the design point's inlet pressures (a flight condition's cooling air: the ram
        # pressure times the fan's ratio)
        P = np.array(prob.get_val("P", units="Pa"), dtype=float)
        for i, side in enumerate(SIDES):
            out[f"P_in_{side}_Pa"] = float(P[i])
    if conditions:
        out["conditions"] = {c.condition: condition_rating(prob, c) for c in conditions}
    return out


def condition_rating(prob, cond):
    """The sized core at one further operating condition: its duty margin (``ln UA /
    UA_required``, >= 0 where the core delivers the condition's duty), inlet pressures,
    pressure drops, outlet Mach numbers and Reynolds numbers, by side."""
    at = f"at_{cond.condition}."
    out = {"duty_W": float(cond.Q),
           "duty_margin": float(np.real(prob.get_val(at + "duty_margin")[0]))}
    values = {"P_in": prob.get_val(at + "P", units="Pa"), "dP": prob.get_val(at + "dP",
                                                                               units="Pa"),
              "mach_out": prob.get_val(at + "mach_out"), "Re": prob.get_val(at + "Re")}
    for name, val in values.items():
        unit = "_Pa" if name in ("P_in", "dP") else ""
        for i, side in enumerate(SIDES):
            out[f"{name}_{side}{unit}"] = float(np.real(val[i]))
    return out


def core_dimensions(prob, layer_pattern):
    """Frontal dimensions and layer counts of a sized stack (engineering physics).

    The stack fixes the width-cells product ``X = N W``; the block is given the most nearly
    square face that has a whole number ``N`` of cells: ``N = round(sqrt(X / pitch))``
    (at least 1) with the cell ``pitch = sum p (b + t)``, ``W = X / N``, ``H = N pitch``.

    Returns
    -------
    dict
        ``width_m``, ``height_m``, ``length_m``, ``cells``, ``layers_cold``, ``layers_hot``,
        ``layer_pattern``, ``wall_resistance_share`` (of the overall ``1/UA``).
    """
    p = np.array(layer_pattern, dtype=float)
    X = float(prob.get_val("X", units="m")[0])
    pitch = float(np.sum(p * (np.asarray(prob.get_val("b", units="m"))
                              + np.asarray(prob.get_val("t", units="m")))))
    cells = max(1, int(round(np.sqrt(X / pitch))))
    return {"width_m": X / cells, "height_m": cells * pitch,
            "length_m": float(prob.get_val("L", units="m")[0]), "cells": cells,
            "layers_cold": int(cells * p[0]), "layers_hot": int(cells * p[1]),
            "layer_pattern": [int(v) for v in p],
            "wall_resistance_share": float(prob.get_val("R_wall")[0] * prob.get_val("UA")[0])}


class _Counter:
    """Model and gradient evaluations of one study run."""

    def __init__(self):
        self.model, self.gradient = 0, 0

    def add_driver(self, driver):
        self.model += int(driver.result.model_evals)
        self.gradient += int(driver.result.deriv_evals)


def _optimize(prob, counter, prefix, cons):
    """Run the problem's optimizer from the current design.

    Returns ``(mass, constraint values, failed)``, or None if the final model run failed.
    """
    try:
        # SciPy's driver prints its verdict ("Optimization FAILED." ...) at every start that
        # does not converge; the result records it (optimizer_converged, local_minima_kg)
        with contextlib.redirect_stdout(io.StringIO()):
            failed = not prob.run_driver(case_prefix=prefix).success
    except om.AnalysisError:
        failed = True
    counter.add_driver(prob.driver)
    res = _evaluate(prob, cons)
    counter.model += 1
    if res is None:
        return None
    mass, values = res
    return mass, values, failed


def _setup(prob, settings, recorder_path, n2_path):
    prob.driver = make_optimizer_driver(maxiter=settings.local_maxiter, tol=settings.local_tol,
                                        optimizer=settings.optimizer)
    # the N2 is written as HTML beside the recorder; leaving it out of the recorder saves
    # re-recording the model structure at every multistart
    rec = Recorder(str(recorder_path), record_viewer_data=False)
    prob.driver.add_recorder(rec)
    prob.driver.recording_options["includes"] = ["*"]
    prob.add_recorder(rec)
    prob.recording_options["includes"] = ["*"]
    prob.setup()
    prob.final_setup()
    if n2_path is not None:
        om.n2(prob, outfile=str(n2_path), show_browser=False, title=prob._name)
    return rec


def run_local(dp, bounds, settings, recorder_path, n2_path=None):
    """Local gradient-based sizing of one exchanger from the bounds table's start point."""
    t0 = time.perf_counter()
    with ScratchFile(recorder_path) as scratch:
        return _run_local(dp, bounds, settings, scratch.path, n2_path, t0)


def _run_local(dp, bounds, settings, recorder_path, n2_path, t0):
    prob = build_hx_sizing_problem(dp, settings, bounds, name=f"hx_{dp.id}_local")
    cons = sizing_constraints(dp, bounds, settings)
    _setup(prob, settings, recorder_path, n2_path)
    counter = _Counter()
    _set_design(prob, {v: bounds.start[v] for v in SIZING_VARIABLES}, bounds)
    res = _optimize(prob, counter, "local", cons)
    if res is None:
        raise om.AnalysisError(f"hx {dp.id}: the local optimization ended in a failed model run")
    mass, values, failed = res
    design = _get_design(prob, bounds)
    rating = _rating(prob, settings, dp.conditions)
    prob.record("final")
    prob.cleanup()
    viol = _violation(values, cons)
    return _result(design, mass, values, (not failed) and viol <= 1e-3, viol, counter, t0,
                   rating, extra={"optimizer_converged": not failed})


def _result(design, mass, values, success, viol, counter, t0, rating, extra=None):
    dP = values["dP"]
    out = {"design": _design_record(design), "mass_kg": mass,
           "dP_cold_Pa": float(dP[0]), "dP_hot_Pa": float(dP[1]), "success": bool(success),
           "max_constraint_violation": viol, "model_evaluations": counter.model,
           "gradient_evaluations": counter.gradient, "wall_s": time.perf_counter() - t0}
    out.update(rating)
    out.update(extra or {})
    return out


def run_global(dp, bounds, settings, recorder_path, n2_path=None, seed=None):
    """Global sizing: Latin-hypercube DOE, then gradient searches from the best samples."""
    t0 = time.perf_counter()
    seed = settings.seed if seed is None else seed
    with ScratchFile(recorder_path) as scratch:
        return _run_global(dp, bounds, settings, scratch.path, n2_path, seed, t0)


def _run_global(dp, bounds, settings, recorder_path, n2_path, seed, t0):
    prob = build_hx_sizing_problem(dp, settings, bounds, name=f"hx_{dp.id}_global")
    cons = sizing_constraints(dp, bounds, settings)
    _setup(prob, settings, recorder_path, n2_path)
    counter = _Counter()
    meta = {var: {"size": 1 if var == "L" else 2, "lower": bounds.lower[var],
                  "upper": bounds.upper[var]} for var in SIZING_VARIABLES}
    criterion = None if settings.criterion == "random" else settings.criterion
    generator = om.LatinHypercubeGenerator(samples=settings.samples, criterion=criterion,
                                           seed=seed)
    samples = []
    for i, case in enumerate(generator(meta)):
        design = {name: np.asarray(val, dtype=float) for name, val in case}
        _set_design(prob, design, bounds)
        res = _evaluate(prob, cons)
        counter.model += 1
        if res is None:
            continue
        prob.record(f"doe_{i}")
        mass, values = res
        samples.append((_violation(values, cons), mass, design))
    if not samples:
        raise om.AnalysisError(f"hx {dp.id}: every DOE sample failed to evaluate")
    # best feasible samples first (by mass), then the least infeasible
    samples.sort(key=lambda s: (s[0] > 0.0, s[0] if s[0] > 0.0 else s[1]))
    starts = _distinct(samples, bounds, settings.starts)
    best, minima = None, []
    for k, design in enumerate(starts):
        _set_design(prob, design, bounds)
        res = _optimize(prob, counter, f"start_{k}", cons)
        if res is None:
            continue
        mass, values, failed = res
        viol = _violation(values, cons)
        minima.append({"start": k, "mass_kg": mass, "feasible": viol <= 1e-3,
                       "converged": not failed})
        if viol <= 1e-3 and (best is None or mass < best[0]):
            best = (mass, values, _get_design(prob, bounds), failed)
    if best is None:
        raise om.AnalysisError(f"hx {dp.id}: no gradient search from the DOE reached a "
                               f"feasible design")
    mass, values, design, failed = best
    _set_design(prob, design, bounds)
    _evaluate(prob, cons)
    counter.model += 1
    rating = _rating(prob, settings, dp.conditions)
    prob.record("final")
    prob.cleanup()
    return _result(design, mass, values, True, _violation(values, cons), counter, t0, rating,
                   extra={"seed": seed, "doe_samples": settings.samples,
                          "feasible_samples": sum(1 for s in samples if s[0] == 0.0),
                          "starts": len(starts), "local_minima_kg": _cluster(minima)})


def _scaled(design, bounds):
    return np.concatenate([np.atleast_1d((design[v] - bounds.lower[v])
                                         / (bounds.upper[v] - bounds.lower[v]))
                           for v in SIZING_VARIABLES])


def _distinct(samples, bounds, n, min_distance=0.15):
    """The first ``n`` sample designs that lie apart in the scaled design space."""
    chosen, scaled = [], []
    for _, _, design in samples:
        x = _scaled(design, bounds)
        if all(np.linalg.norm(x - y) / np.sqrt(x.size) > min_distance for y in scaled):
            chosen.append(design)
            scaled.append(x)
        if len(chosen) == n:
            break
    return chosen


def _cluster(minima, rel=1e-3):
    """Distinct feasible optimum masses found by the gradient searches, ascending."""
    masses = sorted(m["mass_kg"] for m in minima if m["feasible"])
    out = []
    for m in masses:
        if not out or m > out[-1] * (1.0 + rel):
            out.append(m)
    return out


def size_hx(hx="all", method="both", fin_efficiency=None, case=None, out=None, seed=None,
            optimizer=None, verbose=False):
    """Per-HX minimum-mass sizing of the design points (the ``t2t size-hx`` command).

    Parameters
    ----------
    hx : str or int
        Exchanger id (``'1'`` to ``'6'`` for the shipped table) or ``'all'``.
    method : {'local', 'global', 'both'}
    fin_efficiency : {'fixed', 'variable', 'both'}, optional
        Overrides the case file's setting. ``'both'`` runs the study twice and compares the
        optimum designs in the report; ``hx_sizing.json`` then holds the fixed-efficiency
        results and ``hx_sizing_variable.json`` the variable ones.
    case : path-like or dict, optional
        Sizing case file (``cases/hx_sizing.toml`` by default).
    out : path-like, optional
        Output folder (``reports/hx_<hx>/`` by default).
    seed : int, optional
        DOE seed of the global method (overrides the case file).
    optimizer : {'slsqp', 'ipopt', 'auto'}, optional
        Gradient optimizer of the local searches (any letter case): SciPy SLSQP, or IPOPT
        (pyOptSparse's where pyOptSparse has it, else cyipopt's: ``pip install
        "t2t-mdao[ipopt]"``). By default pyOptSparse's best optimizer when it is installed,
        else SLSQP.
    verbose : bool
        Print the result table row by row.

    Returns
    -------
    dict or None
        The content of ``hx_sizing.json``: ``{id: {"name": ..., method: {...}}}`` (None on
        the ranks other than 0 of ``mpiexec -n N t2t size-hx``, where rank 0 writes it).
    """
    points, bounds, settings = load_sizing_case(case)
    modes = FIN_EFFICIENCY_MODES + ("both",)
    if fin_efficiency is not None and fin_efficiency not in modes:
        raise UserInputError(f"--fin-efficiency {fin_efficiency!r} is not allowed; allowed: "
                             f"{', '.join(modes)}")
    fin_efficiency = fin_efficiency or settings.fin_efficiency
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**31:
            raise UserInputError(f"--seed {seed!r} is out of range; allowed 0 <= seed < 2**31")
        settings.seed = seed
    # the local searches' optimizer (checked before anything is written)
    settings.optimizer = (None if optimizer is None
                          else resolve_optimizer(optimizer, f"--optimizer {optimizer!r}"))
    if method not in METHODS + ("both",):
        raise UserInputError(f"--method {method!r} is not allowed; allowed: local, global, both")
    methods = METHODS if method == "both" else (method,)
    ids = _select(points, hx)  # (the loader checked that every duty can be transferred)
    folder = RunFolder(out, default=f"hx_{hx}", kind="size-hx")
    run_modes = FIN_EFFICIENCY_MODES if fin_efficiency == "both" else (fin_efficiency,)
    # every (fin efficiency, exchanger, method) sizing is independent: under MPI
    # (`mpiexec -n N t2t size-hx`) the ranks share them round-robin
    jobs = [(mode, hx_id, m) for mode in run_modes for hx_id in ids for m in methods]
    comm = mpi_world()
    with staging(folder, comm) as out_dir:
        if verbose and world_rank() == 0:
            print(TABLE_HEADER, flush=True)
        mine = {}
        for mode, hx_id, m in deal(jobs, comm):
            tag = f"_{mode}" if len(run_modes) > 1 else ""
            runner = run_local if m == "local" else run_global
            mine[mode, hx_id, m] = result = runner(
                points[hx_id], bounds, replace(settings, fin_efficiency=mode),
                out_dir / f"hx_{hx_id}_{m}{tag}.sql", out_dir / f"n2_hx_{hx_id}_{m}{tag}.html")
            if verbose:
                rank = f"  [rank {comm.rank}]" if comm is not None else ""
                print(format_row(hx_id, m, result) + (f"  ({mode})" if tag else "") + rank,
                      flush=True)
        if comm is not None:
            gathered = gather(comm, mine)
            if comm.rank != 0:
                return None
            mine = {key: r for part in gathered for key, r in part.items()}
        primary = None
        for mode in run_modes:
            results = {}
            for hx_id in ids:
                dp = points[hx_id]
                results[hx_id] = {"name": dp.name, "subsystem": dp.subsystem,
                                  "fluids": list(dp.fluids), "fin_efficiency": mode,
                                  **{m: mine[mode, hx_id, m] for m in methods}}
            atomic_write_json(out_dir / f"hx_sizing_{mode}.json", results)
            if primary is None:
                primary = results
        atomic_write_json(out_dir / "hx_sizing.json", primary)
        from t2t_mdao.post.hx_sizing_report import write_sizing_report
        write_sizing_report(out_dir)
    return primary


def _select(points, hx):
    hx = str(hx).strip()
    if hx == "all":
        return list(points)
    if hx not in points:
        raise UserInputError(f"--hx {hx!r} is not a known exchanger id; allowed: "
                             f"{', '.join(points)} or all")
    return [hx]


TABLE_HEADER = (f"{'HX':>3} {'method':<7} {'mass kg':>10} {'dP cold Pa':>11} {'dP hot Pa':>11} "
                f"{'L m':>7} {'evals':>7} {'s':>7}")


def format_row(hx_id, method, r):
    """One line of the sizing table."""
    return (f"{hx_id:>3} {method:<7} {r['mass_kg']:>10.4f} {r['dP_cold_Pa']:>11.1f} "
            f"{r['dP_hot_Pa']:>11.1f} {r['design']['L_m']:>7.4f} {r['model_evaluations']:>7d} "
            f"{r['wall_s']:>7.2f}")


def format_table(results):
    """The compact table printed by ``t2t size-hx``."""
    lines = [TABLE_HEADER]
    for hx_id, entry in results.items():
        for m in METHODS:
            if m in entry:
                lines.append(format_row(hx_id, m, entry[m]))
    return "\n".join(lines)
