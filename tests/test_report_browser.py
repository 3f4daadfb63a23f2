"""``report.html`` and ``comparison.html`` as an engineer sees them, and in headless Chromium.

One real run folder (the baseline case's first two segments: a thermal run with limits,
exchangers and exergy, ~25 s). The pages' content is checked from their HTML (always); the
rendering in headless Chromium (``/usr/bin/chromium``, the Debian package ``chromium``;
these tests are skipped when it is missing): a test-only copy of each page next to it
carries a small script that records every failed resource, script error and
``console.error``, and after loading writes a verdict into the page (images that did not
load, in-page links without their target, a page wider than the 1280 px window), which
``--dump-dom`` prints; the console messages Chromium logs are read from its stderr, and
every relative link is checked on disk. The checker itself is tested on a broken page.
"""

import html
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from t2t_mdao.post.compare import compare_runs, comparison_html
from t2t_mdao.post.reports import (
    PLOT_GROUPS,
    key_units,
    limit_rows,
    optimization_section,
    shown_units,
    write_report_html,
)
from t2t_mdao.post.results import load_run
from t2t_mdao.studies.run import run_case

from helpers import short_case_data

CHROMIUM = Path("/usr/bin/chromium")
needs_chromium = pytest.mark.skipif(
    not CHROMIUM.is_file(),
    reason="headless Chromium (/usr/bin/chromium) is not installed: "
           "apt-get install -y chromium")

#: Recorded before anything else loads; the verdict is written after the load event.
CHECK_SCRIPT = """<script>
(function () {
  var problems = [];
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) {
      problems.push("failed to load " + (t.getAttribute("src") || t.getAttribute("href")));
    } else {
      problems.push("script error: " + e.message);
    }
  }, true);
  var consoleError = console.error;
  console.error = function () {
    problems.push("console.error: " + Array.prototype.join.call(arguments, " "));
    consoleError.apply(console, arguments);
  };
  window.addEventListener("load", function () {
    setTimeout(function () {
      var v = {problems: problems, images: [], links: [], srcs: []};
      Array.prototype.forEach.call(document.images, function (img) {
        var src = img.getAttribute("src");
        v.images.push(src);
        if (!img.complete || img.naturalWidth === 0) {
          v.problems.push("image did not load: " + src);
        } else if (img.getBoundingClientRect().width < 100) {
          v.problems.push("image drawn " + img.getBoundingClientRect().width + " px wide: " + src);
        }
      });
      document.querySelectorAll("[src]").forEach(function (el) {
        v.srcs.push(el.getAttribute("src"));
      });
      document.querySelectorAll("a[href]").forEach(function (a) {
        var href = a.getAttribute("href");
        v.links.push(href);
        if (href.charAt(0) === "#" && !document.getElementById(href.slice(1))) {
          v.problems.push("in-page link without a target: " + href);
        }
      });
      var root = document.documentElement;
      if (root.scrollWidth > root.clientWidth + 1) {
        v.problems.push("page wider than the window: " + root.scrollWidth + " > " +
                        root.clientWidth + " px");
      }
      var pre = document.createElement("pre");
      pre.id = "t2t-verdict";
      pre.textContent = JSON.stringify(v);
      document.body.appendChild(pre);
    }, 0);
  });
})();
</script>"""


def chromium(args, profile, timeout=180):
    """Run headless Chromium with a fresh profile, no network services; (stdout, stderr)."""
    cmd = [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--hide-scrollbars", f"--user-data-dir={profile}",
           "--window-size=1280,2000", *args]
    run = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout, run.stderr


def browser_problems(page, tmp_path):
    """What headless Chromium finds wrong with ``page`` (a list of one-line problems) and
    the verdict (``images``, ``links``, ``srcs`` of the page)."""
    text = page.read_text()
    head = re.search(r"<head[^>]*>", text, re.IGNORECASE)
    assert head, f"{page} has no <head>"
    copy = page.with_name(f"_browser_check_{page.name}")
    copy.write_text(text[:head.end()] + CHECK_SCRIPT + text[head.end():])
    try:
        out, err = chromium(["--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                             "--dump-dom", copy.as_uri()], tmp_path / "profile")
    finally:
        copy.unlink()
    found = re.search(r'<pre id="t2t-verdict">(.*?)</pre>', out, re.DOTALL)
    if not found:
        return ["the check script wrote no verdict (did the page load?)"], {}
    verdict = json.loads(html.unescape(found.group(1)))
    problems = list(verdict["problems"])
    problems += [f"console: {line.split('CONSOLE', 1)[1]}" for line in err.splitlines()
                 if ":CONSOLE" in line]
    for ref in verdict["links"] + verdict["srcs"]:
        if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:|^//", ref):
            problems.append(f"external or absolute reference: {ref}")
        elif not ref.startswith("#") and not (page.parent / ref.split("#")[0]).is_file():
            problems.append(f"broken link: {ref}")
    return problems, verdict


# ------------------------------------------------------------------------------------------
# the run folder and its pages
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def thermal_run(tmp_path_factory):
    """A run folder of the baseline case's first two segments."""
    out = tmp_path_factory.mktemp("report") / "baseline2"
    run_case(short_case_data(case="baseline.toml"), out=out)
    return out


@pytest.fixture(scope="module")
def comparison(thermal_run, tmp_path_factory):
    """``compare_runs`` of the run and a copy of its summary with other fuel and HX 1."""
    tmp = tmp_path_factory.mktemp("compare")
    other = tmp / "heavier"
    other.mkdir()
    summary = json.loads((thermal_run / "summary.json").read_text())
    summary["fuel_total_kg"] += 12.5
    summary["hx"]["1"]["mass_kg"] *= 1.1
    (other / "summary.json").write_text(json.dumps(summary))
    out = tmp / "comparison"
    table = compare_runs([thermal_run, other], out=out)
    return out / "comparison.html", table


@pytest.fixture(scope="module")
def optimized_folder(thermal_run, tmp_path_factory):
    """A copy of the run folder whose report has an optimization section: the run's design
    as the optimum, a start 20 % away, HX 1's s_cold at the lower bound."""
    folder = tmp_path_factory.mktemp("optimized") / "opt"
    shutil.copytree(thermal_run, folder)
    summary = json.loads((folder / "summary.json").read_text())
    design = {i: {k: hx[k] for k in ("s_cold_mm", "s_hot_mm", "L_m")}
              for i, hx in summary["hx"].items()}
    start = {i: {k: 1.2 * v for k, v in d.items()} for i, d in design.items()}
    optimization = {"objective": "fuel", "objective_units": "kg", "initial": 1000.0,
                    "final": 990.0, "improvement_percent": 1.0, "start": "individual",
                    "start_design": start, "design": design, "success": True,
                    "message": "Optimization terminated successfully",
                    "max_constraint_violation": 0.0, "iterations": 3,
                    "bounds": {"s_mm": [design["1"]["s_cold_mm"], 3.0], "L_m": [0.05, 1.0]}}
    (folder / "optimization.json").write_text(json.dumps(optimization))
    plots = sorted(p.name for p in folder.glob("*.png"))
    write_report_html(folder, summary, plots)
    return folder, optimization


# ------------------------------------------------------------------------------------------
# content (no browser)
# ------------------------------------------------------------------------------------------
def test_limits_have_margins_and_where(thermal_run):
    summary = json.loads((thermal_run / "summary.json").read_text())
    run = load_run(thermal_run)
    rows = {r.label: r for r in limit_rows(summary, run)}
    tank = rows["Fuel tank temperature"]
    assert tank.value == summary["max_K"]["fuel_tank"]
    assert tank.limit == summary["limits_K"]["fuel"]
    assert tank.margin == pytest.approx(tank.limit - tank.value, rel=1e-12)
    assert tank.status in ("ok", "tight") and tank.margin > 0.0
    peak = run.peak("T_tank", units="K")
    assert (tank.phase, tank.time) == (peak.phase, peak.time)
    assert tank.phase in run.phases and 0.0 <= tank.time <= summary["mission_duration_s"]
    speed = rows["IPP shaft speed"]
    assert (speed.value, speed.limit, speed.units) == (
        summary["ipp_max_speed_rpm"], summary["ipp_speed_limit_rpm"], "rpm")
    # a quantity without a limit is shown for information; the fuel left is a lower limit
    assert rows["LCA reservoir temperature"].status == "info"
    fuel = rows["Fuel remaining (mission minimum)"]
    assert (fuel.kind, fuel.limit, fuel.phase) == ("min", 0.0, run.phases[-1])
    assert fuel.margin == pytest.approx(summary["fuel_remaining_kg"])
    # every exchanger with a cooling-air fan: its highest pressure ratio, no limit (original
    # physics)
    fans = [r for r in rows.values() if "fan pressure ratio" in r.label]
    assert fans and all(r.limit is None and r.phase in run.phases for r in fans)
    # an exceeded limit is red
    hot = dict(summary, max_K={**summary["max_K"], "fuel_tank": tank.limit + 1.0})
    assert {r.label: r for r in limit_rows(hot)}["Fuel tank temperature"].status == "bad"
    assert {r.label: r for r in limit_rows(hot)}["Fuel tank temperature"].phase is None


def test_report_is_headline_plots_details(thermal_run):
    page = (thermal_run / "report.html").read_text()
    order = [page.index(f"id='{s}'") for s in ("headline", "plots", "details")]
    assert order == sorted(order)
    headline = page[order[0]:order[1]]
    assert "Limits and margins" in headline and "Fuel tank temperature" in headline
    assert re.search(r"seg0[12], t = [\d,]+ s", headline)
    assert "exergy_destroyed.png" in headline and (thermal_run / "exergy_destroyed.png").is_file()
    for units in ("kg", "kPa", "mm", "GJ", "rpm"):
        assert f"<th>{units}</th>" in headline or f">{units}</td>" in headline, units
    # every plot the run wrote is on the page, the mission plots in their groups
    pngs = {p.name for p in thermal_run.glob("*.png")}
    assert pngs == set(re.findall(r"<img src='([^']+)'", page))
    titles = [t for t, group in PLOT_GROUPS if any(f"{s}.png" in pngs for s, _ in group)]
    positions = [page.index(f"<h3>{html.escape(t)}</h3>", order[1]) for t in titles]
    assert positions == sorted(positions) and len(titles) >= 5
    assert page.count("<figcaption>") == len(pngs)
    # the details: the rest of the summary with units from the key suffixes
    details = page[order[2]:]
    assert "timing_s" in details and "min_entropy_generation_W_per_K" in details
    assert "<td class='t'>W/K</td>" in details
    assert "Fuel tank temperature" not in details
    assert "http://" not in page and "https://" not in page


@pytest.mark.parametrize("key, units", [
    ("fuel_total_kg", "kg"), ("max_K", "K"), ("wall_s", "s"),
    ("min_entropy_generation_W_per_K", "W/K"), ("exergy_destroyed_GJ", "GJ"),
    ("dP_cold_Pa", "Pa"), ("ipp_max_speed_rpm", "rpm"), ("thrust_shortfall_max_N", "N"),
    ("s_cold_mm", "mm"), ("L_m", "m"), ("H_star_over_LHV_min", ""), ("nodes", ""),
    ("improvement_percent", "percent"), ("A_c_m2", "m**2")])
def test_units_from_key_suffixes(key, units):
    # OpenMDAO's unit strings, which a page writes as text
    assert key_units(key) == units
    assert shown_units(key) == {"percent": "%", "m**2": "m²"}.get(units, units)


def test_optimization_section_tabulates_the_design_changes():
    start = {"1": {"s_cold_mm": 1.0, "s_hot_mm": 2.0, "L_m": 0.5}}
    design = {"1": {"s_cold_mm": 0.8, "s_hot_mm": 2.0, "L_m": 0.55}}
    opt = {"objective": "exergy", "objective_units": "GJ", "initial": 480.0, "final": 470.0,
           "success": False, "design": design, "start_design": {"1": {}},
           "bounds": {"s_mm": [0.8, 3.0], "L_m": [0.05, 1.0]}}
    section = optimization_section(opt, start, convergence_png=None)
    assert section.startswith("<section id='optimization'>") and "<img" not in section
    row = re.search(r"<tr><td class='t'>1</td>(.*?)</tr>", section).group(1)
    cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
    # start, optimum, change % of s_cold (at its lower bound: marked), s_hot, L
    assert cells == ["1.000", "0.800 †", "-20.0", "2.000", "2.000", "+0.0", "0.5000", "0.5500",
                     "+10.0"]
    assert "<tr class='bad'><td class='t'>converged</td>" in section
    # the start defaults to the optimization's own
    assert "<td>-</td>" in optimization_section(opt, convergence_png=None)
    assert "<img src='convergence.png'" in optimization_section(opt, start)


def test_comparison_page_highlights_the_differences(comparison):
    page_path, table = comparison
    page = page_path.read_text()
    assert page == comparison_html(table)
    assert "<th class='t'>units</th>" in page and "baseline2 (reference)" in page
    fuel = re.search(r"<td class='t'>fuel total</td><td class='t'>kg</td>(.*?)</tr>",
                     page).group(1)
    assert "class='diff'" in fuel and "Δ +12.5" in fuel
    engines = re.search(r"<td class='t'>fuel engines</td>(.*?)</tr>", page).group(1)
    assert "diff" not in engines
    # the JSON keeps its rows (labels with their units)
    assert table["mission"]["fuel total, kg"][1] - table["mission"]["fuel total, kg"][0] \
        == pytest.approx(12.5)
    assert np.isclose(table["hx"]["1"]["mass, kg"][1], 1.1 * table["hx"]["1"]["mass, kg"][0])


# ------------------------------------------------------------------------------------------
# headless Chromium
# ------------------------------------------------------------------------------------------
@needs_chromium
def test_the_browser_check_finds_a_broken_page(tmp_path):
    page = tmp_path / "broken.html"
    page.write_text("<!DOCTYPE html><html><head><meta charset='utf-8'></head><body>"
                    "<img src='missing.png'><a href='#nowhere'>x</a><a href='gone.html'>y</a>"
                    "<a href='https://example.invalid/'>z</a><div style='width:3000px'>w</div>"
                    "<script>console.error('boom'); undefinedFunction();</script></body></html>")
    problems, verdict = browser_problems(page, tmp_path)
    text = "\n".join(problems)
    for fragment in ("failed to load missing.png", "image did not load: missing.png",
                     "in-page link without a target: #nowhere", "broken link: gone.html",
                     "external or absolute reference: https://example.invalid/",
                     "page wider than the window", "console.error: boom",
                     "undefinedFunction is not defined"):
        assert fragment in text, f"{fragment!r} not in:\n{text}"
    assert verdict["images"] == ["missing.png"]


@needs_chromium
def test_report_renders_in_chromium(thermal_run, tmp_path):
    problems, verdict = browser_problems(thermal_run / "report.html", tmp_path)
    assert problems == []
    assert len(verdict["images"]) == len(list(thermal_run.glob("*.png"))) >= 10
    assert {"#headline", "#plots", "#details", "summary.json", "n2.html"} <= set(verdict["links"])


@needs_chromium
def test_optimization_report_renders_in_chromium(optimized_folder, tmp_path):
    folder, _ = optimized_folder
    page = (folder / "report.html").read_text()
    assert "id='optimization'" in page and "Design changes per exchanger" in page
    assert " †</td>" in page  # HX 1's s_cold at its lower bound
    problems, verdict = browser_problems(folder / "report.html", tmp_path)
    assert problems == []
    assert "#optimization" in verdict["links"] and "optimization.json" in verdict["links"]


@needs_chromium
def test_comparison_renders_in_chromium(comparison, tmp_path):
    problems, _ = browser_problems(comparison[0], tmp_path)
    assert problems == []
