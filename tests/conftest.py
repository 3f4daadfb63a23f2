"""Shared test helpers."""

import os
import warnings

import pytest

warnings.filterwarnings("ignore", category=DeprecationWarning)
os.environ.setdefault("MPLBACKEND", "Agg")
# OpenMDAO writes reports next to the running script unless told otherwise.
os.environ.setdefault("OPENMDAO_REPORTS", "0")


@pytest.fixture
def tmp_out(tmp_path):
    """An empty output folder for a run."""
    out = tmp_path / "out"
    return out


#: Test files whose module fixtures fly missions or run whole studies, heaviest first (CPU
#: seconds of ``python benchmarks/test_suite.py``). They are collected first, and
#: ``--no-loadscope-reorder`` (pyproject) keeps that order, so that the two workers of
#: ``--dist loadfile`` take them before the light files (longest first) and finish together.
HEAVY_FILES = ("test_thermal_mission.py", "test_hx_sizing_study.py", "test_optimize.py",
               "test_mission.py", "test_faults.py", "test_examples.py", "test_hx_transient.py",
               "test_hx_transient_study.py", "test_run_thermal.py",
               "test_hx_sizing_engineering.py", "test_report_browser.py",
               "test_mission_conditions.py", "test_doe.py", "test_load_run.py")


def pytest_collection_modifyitems(items):
    rank = {name: k for k, name in enumerate(HEAVY_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(HEAVY_FILES)))
