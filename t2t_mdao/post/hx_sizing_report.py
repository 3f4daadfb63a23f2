"""Plots and the HTML report of a sizing study."""

import html
import json
from pathlib import Path

import numpy as np

from t2t_mdao.post.figures import pyplot

DESIGN_KEYS = ("s", "h", "l", "tf", "t")


def plot_mass_comparison(results, path, title="Minimum-mass sizing: local vs global"):
    """Bar chart of the local and global optimum mass of every exchanger (log scale)."""
    plt = pyplot()
    ids = list(results)
    methods = [m for m in ("local", "global") if any(m in results[i] for i in ids)]
    x = np.arange(len(ids))
    width = 0.8 / max(1, len(methods))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, m in enumerate(methods):
        vals = [results[i][m]["mass_kg"] if m in results[i] else np.nan for i in ids]
        bars = ax.bar(x + (k - (len(methods) - 1) / 2) * width, vals, width, label=m)
        ax.bar_label(bars, fmt="%.3g", fontsize=7)
    ax.set_xticks(x, [f"{i}\n{results[i]['name']}" for i in ids], fontsize=8)
    ax.set_ylabel("core mass, kg")
    ax.set_yscale("log")
    ax.set_title(title)
    ax.legend()
    ax.grid(axis="y", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_fin_efficiency_comparison(fixed, variable, path, method="global"):
    """Optimum mass with fixed and with variable fin efficiency, per exchanger."""
    plt = pyplot()
    ids = [i for i in fixed if i in variable and method in fixed[i] and method in variable[i]]
    x = np.arange(len(ids))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for k, (label, res) in enumerate(
        (("fixed eta_0", fixed), ("variable fin efficiency", variable))
    ):
        bars = ax.bar(
            x + (k - 0.5) * 0.4, [res[i][method]["mass_kg"] for i in ids], 0.4, label=label
        )
        ax.bar_label(bars, fmt="%.3g", fontsize=7)
    ax.set_xticks(x, [f"{i}\n{fixed[i]['name']}" for i in ids], fontsize=8)
    ax.set_ylabel(f"{method} optimum mass, kg")
    ax.set_yscale("log")
    ax.set_title("Fixed vs variable fin efficiency")
    ax.legend()
    ax.grid(axis="y", alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def outside_range(result):
    """``['cold alpha', 'hot Re', ...]``: what of a sizing result lies outside the
    Manglik-Bergles data range (empty for results written before the flags existed)."""
    return [f"{side} {name}" for side, flags in result.get("correlation_range", {}).items()
            for name, flag in flags.items() if not flag["inside"]]


def _mach(result):
    """Core-outlet Mach numbers of a result ('-' for a liquid side or the original physics)."""
    vals = [result.get(f"mach_out_{side}") for side in ("cold", "hot")]
    return " / ".join("-" if not v else f"{v:.3f}" for v in vals)


def _core(result):
    """``W x H x L`` (mm) and layer counts of a stacked core ('-' without one)."""
    c = result.get("core")
    if not c:
        return "-"
    return (f"{1e3 * c['width_m']:.0f} x {1e3 * c['height_m']:.0f} x {1e3 * c['length_m']:.0f}, "
            f"{c['layers_cold']}/{c['layers_hot']}")


def _table(results, caption):
    head = ("<tr><th>HX</th><th>name</th><th>method</th><th>mass kg</th><th>dP cold Pa</th>"
            "<th>dP hot Pa</th>" + "".join(f"<th>{k} cold/hot mm</th>" for k in DESIGN_KEYS)
            + "<th>L m</th><th>core W x H x L mm, layers cold/hot</th>"
            "<th>Mach out cold/hot</th><th>outside the correlation range</th>"
            "<th>evals</th><th>s</th><th>success</th></tr>")
    rows = []
    for hx_id, entry in results.items():
        for m in ("local", "global"):
            if m not in entry:
                continue
            r = entry[m]
            d = r["design"]
            dims = "".join(f"<td>{d[f'{k}_cold_mm']:.3f} / {d[f'{k}_hot_mm']:.3f}</td>"
                           for k in DESIGN_KEYS)
            rows.append(f"<tr><td>{hx_id}</td><td>{html.escape(entry['name'])}</td><td>{m}</td>"
                        f"<td>{r['mass_kg']:.4f}</td><td>{r['dP_cold_Pa']:.1f}</td>"
                        f"<td>{r['dP_hot_Pa']:.1f}</td>{dims}<td>{d['L_m']:.4f}</td>"
                        f"<td>{_core(r)}</td><td>{_mach(r)}</td>"
                        f"<td>{html.escape(', '.join(outside_range(r)))}</td>"
                        f"<td>{r['model_evaluations']}</td><td>{r['wall_s']:.2f}</td>"
                        f"<td>{r['success']}</td></tr>")
    return f"<table><caption>{html.escape(caption)}</caption>{head}{''.join(rows)}</table>"


def _conditions_table(results):
    """How each sized core serves its further operating conditions ('' without any)."""
    rows = []
    for hx_id, entry in results.items():
        for m in ("local", "global"):
            for name, c in entry.get(m, {}).get("conditions", {}).items():
                rows.append(
                    f"<tr><td>{hx_id}</td><td>{m}</td><td>{html.escape(name)}</td>"
                    f"<td>{c['duty_W'] / 1e3:.2f}</td><td>{c['duty_margin']:+.4f}</td>"
                    + "".join(f"<td>{c[f'P_in_{s}_Pa'] / 1e3:.2f}</td>"
                              f"<td>{c[f'dP_{s}_Pa'] / 1e3:.2f}</td>"
                              f"<td>{c[f'mach_out_{s}']:.3f}</td>" for s in ("cold", "hot"))
                    + "</tr>")
    if not rows:
        return ""
    head = ("<tr><th>HX</th><th>method</th><th>condition</th><th>duty kW</th>"
            "<th>duty margin ln(UA/UA_req)</th>"
            + "".join(f"<th>P in {s} kPa</th><th>dP {s} kPa</th><th>Mach out {s}</th>"
                      for s in ("cold", "hot")) + "</tr>")
    return ("<table><caption>The sized cores at their further operating conditions "
            "(a duty margin >= 0 delivers the duty)</caption>" + head + "".join(rows)
            + "</table>")


def write_sizing_report(out_dir):
    """Write ``hx_mass_comparison.png`` and ``report.html`` for the study in ``out_dir``.

    The report covers ``hx_sizing.json``; when both ``hx_sizing_fixed.json`` and
    ``hx_sizing_variable.json`` are present it adds the fixed-vs-variable comparison.
    """
    out_dir = Path(out_dir)
    results = json.loads((out_dir / "hx_sizing.json").read_text())
    plot_mass_comparison(results, out_dir / "hx_mass_comparison.png")
    first = next(iter(results.values()))
    mode = first["fin_efficiency"]
    physics = next((r["physics"] for r in first.values()
                    if isinstance(r, dict) and "physics" in r), "original")
    parts = [f"<h1>HX minimum-mass sizing ({html.escape(physics)} physics, "
             f"{html.escape(mode)} fin efficiency)</h1>",
             '<img src="hx_mass_comparison.png" alt="mass comparison">',
             _table(results, f"Optimum designs, {mode} fin efficiency"),
             _conditions_table(results)]
    files = {m: out_dir / f"hx_sizing_{m}.json" for m in ("fixed", "variable")}
    if all(f.is_file() for f in files.values()):
        fixed, variable = (json.loads(f.read_text()) for f in files.values())
        if set(fixed) == set(variable):
            plot_fin_efficiency_comparison(fixed, variable,
                                           out_dir / "fin_efficiency_comparison.png")
            other = variable if mode == "fixed" else fixed
            other_mode = "variable" if mode == "fixed" else "fixed"
            parts += ["<h2>Fixed vs variable fin efficiency</h2>",
                      '<img src="fin_efficiency_comparison.png" alt="fin efficiency comparison">',
                      _table(other, f"Optimum designs, {other_mode} fin efficiency")]
    style = ("<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
             "margin:1em 0;font-size:12px}td,th{border:1px solid #999;padding:3px 6px}"
             "caption{font-weight:bold;text-align:left}</style>")
    (out_dir / "report.html").write_text(
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>HX sizing</title>{style}"
        f"</head><body>{''.join(parts)}</body></html>\n")
