"""Plots and the HTML report of a design of experiments (``t2t doe``).

Everything here reads the DOE's record (the content of its ``doe.json``,
:func:`t2t_mdao.studies.doe.doe_record`): the factors, the responses, every point's inputs,
responses and status, and the surrogate's check on the held-back points. The plots are

* ``main_effects.png``: each response against each factor (one panel per pair), the
  successful points as dots, the mean response at each level of a factor that takes few
  levels as a line, failed points as crosses on the axis;
* ``scatter_matrix.png``: every pair of the factors and responses (at most
  :data:`MATRIX_MAX` of them), histograms on the diagonal;
* ``surrogate_holdout.png``: the surrogate's prediction of each held-back point against the
  mission's value (when there are held-back points).
"""

import html
import math
from pathlib import Path

import numpy as np

from t2t_mdao.post.figures import pyplot
from t2t_mdao.post.reports import REPORT_CSS

#: The most variables (factors, then responses) the scatter matrix shows.
MATRIX_MAX = 8
#: A factor with at most this many distinct values gets the line of its level means.
LEVELS_MAX = 6


def _label(name, units):
    return f"{name}, {units}" if units else name


def _ok(points):
    return [p for p in points if p["status"] == "ok"]


def plot_main_effects(record, path):
    """Each response against each factor: ``main_effects.png``."""
    plt = pyplot()
    factors, responses = record["factors"], record["responses"]
    ok, bad = _ok(record["points"]), [p for p in record["points"] if p["status"] != "ok"]
    nr, nc = len(responses), len(factors)
    fig, axes = plt.subplots(nr, nc, figsize=(3.2 * nc + 0.8, 2.6 * nr + 0.6), squeeze=False)
    for i, r in enumerate(responses):
        for j, f in enumerate(factors):
            ax = axes[i][j]
            x = np.array([p["inputs"][f["name"]] for p in ok], float)
            y = np.array([p["responses"][r["name"]] for p in ok], float)
            keep = np.isfinite(y)
            ax.plot(x[keep], y[keep], "o", ms=4, alpha=0.7, color="tab:blue")
            levels = np.unique(x[keep])
            if 1 < len(levels) <= LEVELS_MAX:
                means = [np.mean(y[keep][x[keep] == v]) for v in levels]
                ax.plot(levels, means, "-", color="tab:orange", lw=1.5, label="level mean")
            if bad:
                xb = [p["inputs"][f["name"]] for p in bad]
                ax.plot(xb, [0.03] * len(xb), "x", color="tab:red", ms=6,
                        transform=ax.get_xaxis_transform(), label="failed")
            if i == nr - 1:
                ax.set_xlabel(_label(f["name"], f["units"]), fontsize=8)
            if j == 0:
                ax.set_ylabel(_label(r["name"], r["units"]), fontsize=8)
            ax.tick_params(labelsize=7)
            ax.locator_params(axis="x", nbins=4)
            ax.grid(alpha=0.3)
    handles, labels = axes[0][0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="upper right", fontsize=8)
    fig.suptitle(f"Main effects: {record['case']} ({len(ok)} of {len(record['points'])} points "
                 f"flew)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_scatter_matrix(record, path):
    """Every pair of the factors and responses of the successful points:
    ``scatter_matrix.png``; returns the variables shown."""
    plt = pyplot()
    ok = _ok(record["points"])
    variables = ([(f["name"], f["units"], [p["inputs"][f["name"]] for p in ok])
                  for f in record["factors"]]
                 + [(r["name"], r["units"], [p["responses"][r["name"]] for p in ok])
                    for r in record["responses"]])[:MATRIX_MAX]
    n = len(variables)
    fig, axes = plt.subplots(n, n, figsize=(1.9 * n + 0.8, 1.9 * n + 0.6), squeeze=False)
    for i, (name_i, units_i, yi) in enumerate(variables):
        for j, (name_j, units_j, xj) in enumerate(variables):
            ax = axes[i][j]
            x, y = np.array(xj, float), np.array(yi, float)
            if i == j:
                finite = x[np.isfinite(x)]
                if finite.size:
                    ax.hist(finite, bins=min(10, max(3, finite.size)), color="tab:gray")
            else:
                ax.plot(x, y, "o", ms=3, alpha=0.7, color="tab:blue")
            ax.tick_params(labelsize=6)
            ax.locator_params(axis="x", nbins=3)
            ax.locator_params(axis="y", nbins=4)
            if i == n - 1:
                ax.set_xlabel(_label(name_j, units_j), fontsize=7)
            if j == 0:
                ax.set_ylabel(_label(name_i, units_i), fontsize=7)
    fig.suptitle(f"Scatter matrix: {record['case']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return [v[0] for v in variables]


def plot_holdout(record, path):
    """The surrogate's prediction of each held-back point against the mission's value:
    ``surrogate_holdout.png`` (False when there is nothing to plot)."""
    sur = record.get("surrogate") or {}
    entries = [(r, sur.get("responses", {}).get(r["name"], {})) for r in record["responses"]]
    entries = [(r, e) for r, e in entries if e.get("predicted")]
    if not entries:
        return False
    plt = pyplot()
    n = len(entries)
    fig, axes = plt.subplots(1, n, figsize=(3.4 * n + 0.6, 3.4), squeeze=False)
    for ax, (r, e) in zip(axes[0], entries):
        a, p = np.array(e["actual"], float), np.array(e["predicted"], float)
        lo, hi = float(min(a.min(), p.min())), float(max(a.max(), p.max()))
        pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.01
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "-", color="tab:gray", lw=1)
        ax.plot(a, p, "o", color="tab:green")
        r2 = f"R^2 {e['r2']:.4f}, " if e.get("r2") is not None else ""
        ax.set_title(f"{r['name']}\n{r2}RMS {e['rms']:.4g}", fontsize=8)
        ax.set_xlabel("mission" + (f", {r['units']}" if r["units"] else ""), fontsize=8)
        ax.set_ylabel("surrogate" + (f", {r['units']}" if r["units"] else ""), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{sur['kind']} surrogate on {len(sur['holdout'])} held-back points",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def _fmt(value):
    if value is None:
        return "-"
    if isinstance(value, float):
        return "-" if math.isnan(value) else f"{value:.6g}"
    return html.escape(str(value))


def _table(head, rows, caption):
    th = "".join(f"<th>{html.escape(h)}</th>" for h in head)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><caption>{html.escape(caption)}</caption><tr>{th}</tr>{body}</table>"


def _factor_rows(record):
    rows = []
    for f in record["factors"]:
        span = (", ".join(_fmt(float(v)) for v in f["values"]) if f["values"]
                else f"{_fmt(float(f['lower']))} to {_fmt(float(f['upper']))}")
        rows.append([html.escape(f["name"]), html.escape(f["kind"]), span,
                     html.escape(f["units"] or "-")])
    return rows


def _surrogate_rows(sur):
    rows = []
    for name, e in sur["responses"].items():
        rows.append([html.escape(name), html.escape(e["status"]), _fmt(e.get("r2")),
                     _fmt(e.get("rms")), _fmt(e.get("rms_relative")),
                     _fmt(e.get("max_abs_error"))])
    return rows


def _point_rows(record):
    rows = []
    for p in record["points"]:
        status = html.escape(p["status"])
        if p["message"]:
            status = f"<span title=\"{html.escape(p['message'])}\">{status}</span>"
        rows.append([str(p["point"])]
                    + [_fmt(p["inputs"][f["name"]]) for f in record["factors"]]
                    + [_fmt(p["responses"][r["name"]]) for r in record["responses"]]
                    + [status, f"{p['wall_s']:.1f}", str(p.get("rank", 0)),
                       html.escape(p["message"])])
    return rows


def write_doe_report(out_dir, record):
    """The plots and ``report.html`` of a DOE in ``out_dir``; returns the plot files' names.

    Parameters
    ----------
    out_dir : path-like
        The DOE's folder (its doe.csv and points/ beside the report, linked relatively).
    record : dict
        The DOE's record (doe.json).
    """
    out_dir = Path(out_dir)
    plots = []
    if _ok(record["points"]):
        plot_main_effects(record, out_dir / "main_effects.png")
        plot_scatter_matrix(record, out_dir / "scatter_matrix.png")
        plots += ["main_effects.png", "scatter_matrix.png"]
        if plot_holdout(record, out_dir / "surrogate_holdout.png"):
            plots.append("surrogate_holdout.png")
    c = record["counts"]
    s = record["settings"]
    gen = record["generator"]
    detail = {"full_factorial": f"levels {s['levels']}",
              "latin_hypercube": f"{s['samples']} samples, criterion {s['criterion']}, "
                                 f"seed {s['seed']}",
              "csv": f"points {s['points']}"}[gen]
    parts = [f"<h1>Design of experiments: {html.escape(record['case'])}</h1>",
             f"<p>{len(record['points'])} missions ({gen.replace('_', ' ')}, {html.escape(detail)}"
             f"): {c['ok']} flew, {c['failed']} failed, {c['error']} errors; "
             f"validated and flown in {record['wall_s']:.1f} s on {record['ranks']} process"
             f"{'es' if record['ranks'] > 1 else ''}. Data: <a href=\"doe.csv\">doe.csv</a>, "
             f"doe.sql (om.CaseReader), doe.json; each mission in points/&lt;point&gt;/.</p>",
             _table(["factor", "type", "levels or range", "units"], _factor_rows(record),
                    "Factors")]
    for name in plots:
        parts.append(f'<img src="{name}" alt="{name[:-4]}">')
    sur = record.get("surrogate")
    if sur:
        parts.append(_table(["response", "status", "R^2", "RMS", "RMS / range", "max error"],
                            _surrogate_rows(sur),
                            f"{sur['kind']} surrogate: trained on {len(sur['train'])} points, "
                            f"checked on {len(sur['holdout'])} held back "
                            f"({', '.join(str(k) for k in sur['holdout']) or 'none'})"))
    head = (["point"] + [f["name"] for f in record["factors"]]
            + [r["name"] for r in record["responses"]] + ["status", "wall s", "rank", "message"])
    parts.append(_table(head, _point_rows(record), "Points"))
    # the run reports' style (t2t_mdao/post/reports.py), plus the DOE's bare plots
    style = f"<style>{REPORT_CSS}img{{max-width:100%;display:block;margin:1em 0}}</style>"
    (out_dir / "report.html").write_text(
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>DOE "
        f"{html.escape(record['case'])}</title>{style}</head><body>{''.join(parts)}"
        f"</body></html>\n")
    return plots
