"""The physical domain of a mission: the limits every converged phase is checked against."""

import numpy as np
import openmdao.api as om
import pytest

from t2t_mdao.config.data import cases_dir
from t2t_mdao.config.mission_case import Segment, load_mission_case
from t2t_mdao.errors import PhysicalDomainError, UserInputError
from t2t_mdao.mission.builders import mission_builders
from t2t_mdao.mission.domain import DomainLimit, check_phase


def test_violation_finds_the_first_bad_node_of_the_checked_column():
    limit = DomainLimit("T", "K", lo=220.0, hi=420.0, column=1)
    T = np.array([[100.0, 300.0], [500.0, 400.0], [300.0, 421.0], [300.0, 10.0]])
    assert limit.violation(T) == 2  # column 0 is not this limit's
    assert limit.violation(T[:2]) is None
    assert DomainLimit("m", "kg", lo=0.0).violation(np.array([[1.0], [np.nan]])) == 1
    assert DomainLimit("m", "kg", lo=0.0).range_text() == ">= 0 kg"
    assert limit.range_text() == "220 to 420 K"


class _Phase:
    """The two timeseries a check reads, as a solved phase gives them."""

    def __init__(self, **series):
        self.series = series

    def get_val(self, name, units=None):
        return self.series[name.split(".", 1)[1]]


def test_a_phase_outside_its_domain_is_a_user_error_and_an_analysis_error():
    seg = Segment(index=3, description="cruise", t_start=0.0, duration=10.0,
                  mach=(0.8, 0.8), alt_m=(1e4, 1e4))
    phase = _Phase(time=np.array([[0.0], [5.0], [10.0]]),
                   m_fuel=np.array([[10.0], [0.0], [-2.5]]))
    limit = DomainLimit("m_fuel", "kg", lo=0.0, what="the fuel on board",
                        remedy="vehicle.m_fuel_initial_kg is not enough")
    with pytest.raises(PhysicalDomainError) as info:
        check_phase(phase, seg, [limit])
    msg = str(info.value)
    for fragment in ("segment 3 (cruise)", "t = 10 s", "the fuel on board = -2.5 kg",
                     "allowed >= 0 kg", "vehicle.m_fuel_initial_kg"):
        assert fragment in msg
    assert isinstance(info.value, UserInputError)  # exit status 2 in a run
    assert isinstance(info.value, om.AnalysisError)  # backed off in an optimization
    check_phase(_Phase(time=phase.series["time"], m_fuel=np.ones((3, 1))), seg, [limit])


def test_the_builders_declare_the_fuel_limit():
    case = load_mission_case(cases_dir() / "mission.toml")
    limits = [lim for b in mission_builders(case) for lim in b.domain_limits()]
    assert [lim.series for lim in limits] == ["m_fuel"]
    assert "m_fuel_initial_kg = 25000 kg" in limits[0].remedy
