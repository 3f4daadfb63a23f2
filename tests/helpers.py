"""Shared test helpers (importable from every test module: pytest puts tests/ on the path)."""

import hashlib
import json
import shutil
import sys
from pathlib import Path

import openmdao.api as om
import pytest

from t2t_mdao.config.data import cases_dir, read_design_points
from t2t_mdao.config.mission_case import load_mission_case, read_case_file
from t2t_mdao.mission.problem import build_mission_problem, initialize_mission

#: The shipped per-HX global optima (``t2t size-hx --method global``, seed 0), the
#: exchangers of every thermal case; ``test_hx_sizing_study`` checks that a fresh global
#: sizing still gives them.
SHIPPED_SIZES = cases_dir() / "data" / "hx_sizes_global.json"


def shipped_global_designs():
    """``{hx id: hx_sizing.json record of the global method}`` of the shipped sizes."""
    return {hx_id: entry["global"] for hx_id, entry in
            json.loads(SHIPPED_SIZES.read_text()).items()}


def shipped_global_geometry(hx_id):
    """The rating geometry (``sized_geometry``) of one shipped global optimum."""
    from t2t_mdao.studies.hx_transient import sized_geometry

    return sized_geometry(read_design_points()[hx_id], shipped_global_designs()[hx_id]["design"])


def component_problem(comp, **values):
    """A run problem around one component (promoted I/O, complex step allocated)."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    for k, v in values.items():
        prob.set_val(k, v)
    prob.run_model()
    return prob


#: Profile segments of the short thermal missions (the acceleration from Mach 0 and the
#: transonic climb from 1,000 ft to 35 kft, 483 s).
SHORT_THERMAL_SEGMENTS = 2


def short_case_data(case="integrated.toml", **sections):
    """A shipped case's data flying only the first ``SHORT_THERMAL_SEGMENTS`` segments of the
    profile (``mission.segments``), with ``sections`` (``{section: {field: value}}``) on
    top."""
    data = read_case_file(cases_dir() / case)
    data["mission"]["segments"] = SHORT_THERMAL_SEGMENTS
    for section, values in sections.items():
        data.setdefault(section, {}).update(values)
    return data


def solved_mission(data):
    """The mission problem of case ``data`` (a mapping), set up, seeded and solved; returns
    ``(prob, case)``."""
    case = load_mission_case(data)
    prob = build_mission_problem(case)
    prob.setup()
    initialize_mission(prob, case)
    prob.run_model()
    return prob, case


def folder_snapshot(root):
    """``{relative path: sha256 of its bytes, or '<dir>'}`` of everything under ``root``: two
    snapshots are equal when no file was changed, added or removed."""
    out = {}
    for path in sorted(Path(root).rglob("*")):
        rel = str(path.relative_to(root))
        out[rel] = "<dir>" if path.is_dir() else hashlib.sha256(path.read_bytes()).hexdigest()
    return out


def mpi_launcher():
    """``(mpiexec, t2t)``: the MPI launcher of mpi4py's MPI and the console script beside this
    Python (where the wheels of the ``[mpi]`` extra put them); skips the test without them."""
    try:
        import mpi4py  # noqa: F401
    except ImportError:
        pytest.skip('needs mpi4py and mpiexec: pip install "t2t-mdao[mpi]"')
    found = []
    for name in ("mpiexec", "t2t"):
        beside = Path(sys.executable).parent / name
        found.append(str(beside) if beside.is_file() else shutil.which(name))
    if None in found:
        pytest.skip('needs mpiexec and the t2t console script: pip install -e ".[mpi]"')
    return tuple(found)


def assert_user_error(rc, err, *fragments, out_dir=None):
    """A user error as every command gives one: exit status 2, one line on stderr with each
    of ``fragments``, no traceback, and (with ``out_dir``) nothing written there; returns the
    line."""
    assert rc == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for frag in fragments:
        assert frag in lines[0], lines[0]
    if out_dir is not None:
        assert not out_dir.exists(), "a user error must not write anything"
    return lines[0]
