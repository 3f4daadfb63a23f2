"""t2t-mdao: mission-integrated design of aircraft energy and thermal systems.

Public API
----------
size_hx(...)
    Per-HX minimum-mass sizing (``t2t size-hx``), returns the ``hx_sizing.json`` dict.
build_hx_sizing_problem(design_point, ...)
    Unconfigured ``om.Problem`` sizing one exchanger, for your own driver.
run_case(path_or_dict, out=...)
    One mission simulation (``t2t run``), returns the ``summary.json`` dict.
build_mission_problem(case)
    Unconfigured :class:`~t2t_mdao.mission.problem.MissionProblem` (an ``om.Problem``:
    pre-mission HX bank + dymos trajectory; ``.case``, ``.thermal``, ``.solve_log``).
optimize_case(path_or_dict, objective=..., out=...)
    Mission-integrated HX optimization (``t2t optimize``), returns the ``optimization.json``
    dict.
build_optimization_problem(case)
    The mission problem with the 18 HX design variables, constraints and objective, no
    driver, for your own driver.
compare_runs(dirs, out=...)
    Side-by-side tables of run folders (``t2t compare``).
load_run(dir)
    The results of a run folder as data (:class:`~t2t_mdao.post.results.RunResults`):
    ``.summary``, ``.optimization``, ``.phases``, ``.timeseries(name, units=None)``,
    ``.names()``, ``.to_dataframe()``.

Packages
--------
``config``   case files: schema machinery, mission and sizing cases, data tables, drag polar
``mission``  the mission in dymos: ODE and trajectory, thermal assembly, pre-mission sizing,
             phase solvers, initial states, problem builders
``studies``  per-HX sizing, the single-HX transient study, ``t2t run``, ``t2t optimize``
``post``     plots, reports, an optimization's convergence, ``t2t compare``, run folders
             as data
``components`` (installed from the repository's ``components/``): every subsystem's
             OpenMDAO components

Layers: ``components`` < ``config`` < ``mission`` < ``post`` < ``studies`` < ``cli``; a
module imports only from its own layer or those below it.
"""

__version__ = "0.1.0"

import os
import warnings

#: Environment variables by which MPI launchers (Open MPI, MPICH/Hydra, MVAPICH) give the
#: number of ranks.
MPI_SIZE_VARIABLES = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE")
# Under `mpiexec -n N` (`t2t doe`, docs/doe.md) every rank flies whole missions as serial
# OpenMDAO problems; OpenMDAO's own MPI mode (it needs petsc4py, which the registry lacks)
# must stay off, and it is decided when openmdao is first imported: so here, unless the user
# set it.
if any(os.environ.get(name, "").isdigit() and int(os.environ[name]) > 1
       for name in MPI_SIZE_VARIABLES):
    os.environ.setdefault("OPENMDAO_USE_MPI", "0")

import openmdao.api  # noqa: E402,F401  (sets OpenMDAO's own warning filters first)

# dymos reads OpenMDAO's deprecated INF_BOUND sentinel when it is imported: filter that one
# warning after OpenMDAO's filters and before anything imports dymos, so that no command's
# output starts with it
warnings.filterwarnings("ignore", message=".*INF_BOUND.*")
# every mission phase is solved by its own Newton solver, so OpenMDAO's relevance graph
# treats the phases (and, with them, the model) as atomic for derivatives: by design, and
# said at the set-up of every optimization in a 14-line warning
warnings.filterwarnings("ignore", message=".*nonlinear solver that computes gradients")
# a phase that reaches the round-off floor of its residual stalls (t2t_mdao/mission/solvers.py
# PhaseNewton floor_atol, counted as round_off_stops); OpenMDAO takes a third stalled
# iteration for a bound violation and says so in a 4-line warning naming no bound
warnings.filterwarnings("ignore", message="Your model has stalled three times")

from t2t_mdao.config.sizing_case import load_sizing_case  # noqa: E402,F401
from t2t_mdao.mission.problem import (  # noqa: E402,F401
    MissionProblem,
    build_mission_problem,
    initialize_mission,
)
from t2t_mdao.post.compare import compare_runs  # noqa: E402,F401
from t2t_mdao.post.results import load_run  # noqa: E402,F401
from t2t_mdao.studies.hx_sizing import build_hx_sizing_problem, size_hx  # noqa: E402,F401
from t2t_mdao.studies.optimize import build_optimization_problem, optimize_case  # noqa: E402,F401
from t2t_mdao.studies.run import run_case  # noqa: E402,F401

__all__ = ["size_hx", "build_hx_sizing_problem", "load_sizing_case", "run_case",
           "MissionProblem", "build_mission_problem", "initialize_mission", "optimize_case",
           "build_optimization_problem", "compare_runs", "load_run"]
