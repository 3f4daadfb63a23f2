"""Count how a version of t2t handles the bad-input probes of tests/test_bad_inputs.py.

    python benchmarks/bad_inputs.py PYTHON [--cases DIR] [-j 2] [--json out.json] [-k TEXT]

PYTHON is the interpreter whose ``t2t_mdao`` is probed (``python`` for this checkout; the
interpreter of a virtual environment holding another version to compare with, and
``--cases`` its ``cases/`` folder).

Each probe's input is built (by this interpreter, from the test module's table) in a fresh
folder, then ``PYTHON -m t2t_mdao <argv>`` runs as a subprocess there (300 s timeout,
OPENMDAO_REPORTS=0, MPLBACKEND=Agg). Outcome classes (a probe may be in several):
clean, traceback, accepted, data_loss, other -- judged by the test module's ``problems``.
``--cases DIR`` builds the inputs from another copy of the shipped ``cases/`` folder.
"""

import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

TEST = Path(__file__).resolve().parents[1] / "tests" / "test_bad_inputs.py"
CLASSES = ("clean", "traceback", "accepted", "data_loss", "other")
ENV = {**os.environ, "OPENMDAO_REPORTS": "0", "MPLBACKEND": "Agg"}


def load_module(cases=None):
    sys.path.insert(0, str(TEST.parent))  # the test module imports the tests' helpers
    spec = importlib.util.spec_from_file_location("test_bad_inputs", TEST)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    if cases:
        root = Path(cases).resolve()
        mod.cases_dir = lambda: root
        mod.data_path = lambda name: root / "data" / name
    return mod


def run_t2t(python, argv, cwd, timeout):
    try:
        proc = subprocess.run([python, "-m", "t2t_mdao", *argv], cwd=cwd, env=ENV,
                              capture_output=True, timeout=timeout)
        code, out, err = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as exc:
        code, out, err = None, exc.stdout or b"", exc.stderr or b""
    return code, out.decode(errors="replace"), err.decode(errors="replace")


def make_fixture(mod, python, root):
    case = mod.fixture_case(root / "fixture" / "case")
    out = root / "fixture" / "run"
    code, _, err = run_t2t(python, ["run", str(case), "--out", str(out)], root, 600)
    if code != 0 or not (out / "summary.json").is_file():
        sys.exit(f"fixture run failed (exit {code}):\n{err[-3000:]}")
    return out


def one(mod, python, probe, root, run_dir, timeout, keep):
    pdir = root / "probes" / mod.slug(probe.id)
    work = pdir / "work"
    work.mkdir(parents=True)
    t0 = time.perf_counter()
    try:
        ctx, argv = mod.prepare(probe, work, run_dir)
    except Exception as exc:  # a probe that cannot be built is a bug of the table
        return {"id": probe.id, "group": probe.group, "command": probe.command,
                "classes": ["other"], "code": "build", "line": f"build failed: {exc!r}",
                "problems": [], "wall_s": 0.0}
    before, beside = mod.snapshot(work), set(os.listdir(pdir))
    code, out, err = run_t2t(python, argv, work, timeout)
    outcome = mod.Outcome(code, out, err,
                          mod.harmful_changes(probe, ctx, before, mod.snapshot(work)),
                          mod.outside_changes(ctx, beside))
    found = mod.problems(probe, outcome)
    mod.remove_forbidden(ctx)
    if not keep:
        shutil.rmtree(pdir, ignore_errors=True)
    lines = err.strip().splitlines()
    return {"id": probe.id, "group": probe.group, "command": probe.command or "-",
            "classes": sorted({k for k, _ in found}, key=CLASSES.index) or ["clean"],
            "code": code, "line": lines[-1] if lines else "", "argv": argv,
            "problems": [(k, str(v)) for k, v in found], "wall_s": time.perf_counter() - t0}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("python", help="interpreter whose t2t_mdao is probed")
    ap.add_argument("--cases", help="cases/ folder to build the inputs from")
    ap.add_argument("-j", type=int, default=2, help="probes run at once")
    ap.add_argument("-k", default=None, help="only probes whose id contains this")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument("--keep", action="store_true", help="keep the probe folders")
    args = ap.parse_args()
    mod = load_module(args.cases)
    probes = [p for p in mod.PROBES if args.k is None or args.k in p.id]
    root = Path(tempfile.mkdtemp(prefix="t2t_probes_"))
    t0 = time.perf_counter()
    run_dir = make_fixture(mod, args.python, root)
    with ThreadPoolExecutor(args.j) as pool:
        results = list(pool.map(lambda p: one(mod, args.python, p, root, run_dir,
                                              args.timeout, args.keep), probes))
    if not args.keep:
        shutil.rmtree(root, ignore_errors=True)
    print(f"# {len(results)} probes, PYTHON = {args.python}, cases = "
          f"{args.cases or 'default'}, {time.perf_counter() - t0:.0f} s")
    print(f"{'probe':46s} {'group':11s} {'command':8s} {'exit':>5s}  {'classes':26s} "
          "last stderr line")
    for r in results:
        print(f"{r['id']:46s} {r['group']:11s} {r['command']:8s} {str(r['code']):>5s}  "
              f"{','.join(r['classes']):26s} {r['line'][:150]}")
    totals = Counter(c for r in results for c in r["classes"])
    print("\n# totals (a probe may count in several classes)")
    print("  " + ", ".join(f"{c} {totals.get(c, 0)}" for c in CLASSES))
    print("\n# by group: " + " / ".join(CLASSES))
    for g in mod.GROUPS:
        rs = [r for r in results if r["group"] == g]
        if rs:
            cnt = Counter(c for r in rs for c in r["classes"])
            print(f"  {g:12s} {len(rs):4d}: " + " / ".join(str(cnt.get(c, 0)) for c in CLASSES))
    print("\n# by command: " + " / ".join(CLASSES))
    for cmd in sorted({r["command"] for r in results}):
        rs = [r for r in results if r["command"] == cmd]
        cnt = Counter(c for r in rs for c in r["classes"])
        print(f"  {cmd:12s} {len(rs):4d}: " + " / ".join(str(cnt.get(c, 0)) for c in CLASSES))
    bad = [r["id"] for r in results if r["classes"] != ["clean"]]
    print(f"\n# not clean ({len(bad)}): " + " ".join(bad))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1, default=str))


if __name__ == "__main__":
    main()
