"""Studies on several MPI ranks: each rank a serial OpenMDAO problem, results gathered on rank 0.

``mpiexec -n N t2t doe CASE`` (docs/doe.md) and ``mpiexec -n N t2t size-hx ...`` deal their
independent jobs (DOE points, exchangers) round-robin to the ranks. mpi4py is imported only
when a launcher says this process is one of several ranks (:data:`~t2t_mdao.MPI_SIZE_VARIABLES`),
so a serial study needs no MPI; OpenMDAO's own MPI stays off (importing :mod:`t2t_mdao` under
a launcher sets ``OPENMDAO_USE_MPI=0``): each rank's problems run on their own.

Functions
---------
mpi_world
    ``MPI.COMM_WORLD`` when this process is one of several ranks, else None.
world_rank
    This process's rank (0 when serial).
staging
    The output folder's staging path on every rank (rank 0 owns the
    :class:`~t2t_mdao.output.RunFolder`).
gather
    Every rank's results on rank 0, without a busy wait.
deal
    The jobs of one rank (round-robin).
"""

import os
import sys
import time
from contextlib import ExitStack, contextmanager
from pathlib import Path

from t2t_mdao import MPI_SIZE_VARIABLES
from t2t_mdao.config.casefile import one_line
from t2t_mdao.errors import UserInputError

_WORLD = []  # the MPI communicator of a parallel study, once found (an empty list: serial)


def mpi_world():
    """``MPI.COMM_WORLD`` when this process is one of several MPI ranks, else None.

    The launchers' environment (:data:`MPI_SIZE_VARIABLES`) says so without importing
    mpi4py, so a serial study needs no MPI. Under MPI, OpenMDAO's own MPI must be off
    (``OPENMDAO_USE_MPI=0``, which importing :mod:`t2t_mdao` sets under a launcher): every
    rank flies whole missions as serial problems, and an OpenMDAO problem made under MPI
    would span all ranks.

    Raises
    ------
    UserInputError
        Launched on several ranks without mpi4py, by the mpiexec of another MPI than
        mpi4py's (each process would see a world of one), or with OpenMDAO's MPI on.
    """
    if not _WORLD:
        sizes = {v: os.environ[v] for v in MPI_SIZE_VARIABLES
                 if os.environ.get(v, "").isdigit()}
        if not sizes or max(int(n) for n in sizes.values()) <= 1:
            return None
        var, n = next(iter(sizes.items()))
        try:
            from mpi4py import MPI
        except ImportError:
            raise UserInputError(f"this study runs on {n} MPI ranks ({var} = {n}) but mpi4py is "
                                 f"not installed; allowed: pip install \"t2t-mdao[mpi]\", or one "
                                 f"process (no mpiexec)") from None
        comm = MPI.COMM_WORLD
        if comm.size != int(n):  # every rank would fly every point into the same folder
            library = MPI.Get_library_version().splitlines()[0].strip()
            raise UserInputError(f"the launcher started {n} ranks ({var} = {n}) but mpi4py's "
                                 f"MPI ({library}) sees {comm.size}: that mpiexec is not its "
                                 f"MPI's; allowed: the mpiexec of mpi4py's MPI, e.g. "
                                 f"{Path(sys.executable).parent / 'mpiexec'}")
        _WORLD.append(comm)  # known from here: only rank 0 says what follows (world_rank)
    comm = _WORLD[0]
    from openmdao.utils.mpi import MPI as openmdao_mpi

    if openmdao_mpi is not None:
        raise UserInputError("a study under MPI runs one whole problem per rank, which needs "
                             "OpenMDAO's own MPI off; allowed: OPENMDAO_USE_MPI=0 mpiexec -n "
                             f"{comm.size} t2t ... (docs/doe.md)")
    return comm


def world_rank():
    """This process's MPI rank in a parallel study (0 when serial)."""
    return _WORLD[0].rank if _WORLD else 0


@contextmanager
def staging(folder, comm):
    """A study's staging folder on every rank: rank 0 enters the
    :class:`~t2t_mdao.output.RunFolder` (committed when the block ends well, kept as
    ``<out>.failed/`` otherwise) and tells the others its path."""
    if comm is not None and comm.rank != 0:
        kind, value = comm.bcast(None, root=0)
        if kind == "error":
            raise UserInputError(value)
        yield Path(value)
        return
    with ExitStack() as stack:
        try:
            stack.enter_context(folder)
        except BaseException as exc:
            if comm is not None:
                comm.bcast(("error", one_line(exc)), root=0)
            raise
        if comm is not None:
            comm.bcast(("ok", str(folder.path)), root=0)
        yield folder.path


#: MPI tag of the points' results sent to rank 0.
RESULTS_TAG = 18
#: Seconds between two looks for a message (a waiting rank sleeps instead of spinning).
POLL_S = 0.05


def gather(comm, mine):
    """Every rank's results on rank 0 (a list by rank; None on the others).

    Sent and received without blocking, the waiting ranks polling every :data:`POLL_S`: a
    rank that has done its jobs does not hold a core spinning in ``MPI_Gather`` while
    the others still fly theirs.
    """
    if comm.rank != 0:
        req = comm.isend(mine, dest=0, tag=RESULTS_TAG)
        while not req.Test():
            time.sleep(POLL_S)
        return None
    parts, pending = {0: mine}, set(range(1, comm.size))
    while pending:
        for source in sorted(pending):
            if comm.iprobe(source=source, tag=RESULTS_TAG):
                parts[source] = comm.recv(source=source, tag=RESULTS_TAG)
                pending.discard(source)
        if pending:
            time.sleep(POLL_S)
    return [parts[r] for r in sorted(parts)]


def deal(jobs, comm):
    """The jobs of this rank: every ``size``-th from its rank on (all of them when serial)."""
    jobs = list(jobs)
    return jobs if comm is None else jobs[comm.rank::comm.size]
