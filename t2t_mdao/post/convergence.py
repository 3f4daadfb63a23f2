"""The convergence of an optimization, read back from its driver recorder.

Used by ``t2t optimize`` while it writes its folder and by ``t2t report`` when it rebuilds
one.
"""

from pathlib import Path

import numpy as np
import openmdao.api as om

from t2t_mdao.post.figures import pyplot


def max_violation(values, cons):
    """Largest constraint violation, relative to each bound (0 when feasible).

    Parameters
    ----------
    values : dict
        Constraint name -> value(s).
    cons : dict
        Constraint name -> ``(lower or None, upper or None, units)``.
    """
    worst = 0.0
    for name, (lo, hi, _) in cons.items():
        v = np.asarray(values[name], dtype=float)
        for bound, sign in ((lo, -1.0), (hi, 1.0)):
            if bound is None:
                continue
            bound = np.asarray(bound, dtype=float)  # a scalar or one bound per entry
            scale = np.maximum(np.abs(bound), 1.0)
            worst = max(worst, float(np.max(sign * (v - bound) / scale)))
    return max(worst, 0.0)


def convergence_history(driver_sql, objective, cons):
    """Objective and max constraint violation of every recorded driver evaluation.

    ``objective`` is ``(output name, units, description)``.
    """
    reader = om.CaseReader(str(driver_sql))
    obj_name, units, _ = objective
    f, viol = [], []
    for cid in reader.list_cases("driver", recurse=False, out_stream=None):
        c = reader.get_case(cid)
        f.append(float(c.get_val(obj_name, units=units)[0]))
        viol.append(max_violation({n: c.get_val(n, units=u) for n, (_, _, u) in cons.items()},
                                  cons))
    return np.array(f), np.array(viol)


def plot_convergence(driver_sql, name, objective, cons, out_dir):
    """``convergence.png``: objective and max constraint violation per model evaluation.

    ``name`` is the objective's name (``'fuel'``, ``'exergy'``), ``objective`` its
    ``(output name, units, description)``.
    """
    plt = pyplot()
    f, viol = convergence_history(driver_sql, objective, cons)
    _, units, desc = objective
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    k = np.arange(len(f))
    a1.plot(k, f, "o-", ms=3)
    a1.set_ylabel(f"{desc}, {units}")
    a1.set_title(f"Mission-integrated optimization ({name})")
    a2.semilogy(k, np.maximum(viol, 1e-12), "o-", ms=3, color="C3")
    a2.set_ylabel("max constraint violation\n(relative to the bound)")
    a2.set_xlabel("model evaluation")
    a2.xaxis.get_major_locator().set_params(integer=True)
    for ax in (a1, a2):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(Path(out_dir) / "convergence.png", dpi=110)
    plt.close(fig)
    return "convergence.png"
