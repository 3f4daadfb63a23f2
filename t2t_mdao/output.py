"""Output folders and files of a run: created only after the inputs are validated."""

import json
import os
import shutil
import tempfile
from collections import defaultdict
from itertools import chain
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.core.driver import Driver
from openmdao.core.system import System

#: Where runs write by default, relative to the current folder.
REPORTS_DIR = Path("reports")


def prepare_out_dir(out, default):
    """Create and return the output folder (``reports/<default>/`` when ``out`` is None)."""
    path = Path(out) if out is not None else REPORTS_DIR / default
    path.mkdir(parents=True, exist_ok=True)
    return path.resolve()


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    return obj


def atomic_write_json(path, data):
    """Write ``data`` as JSON through a temporary file, so a reader never sees half a file."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(_jsonable(data), fh, indent=2)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


class ScratchFile:
    """A file written in fast scratch space and moved to its final place when done.

    SQLite recorders commit every case; on a disk each commit costs about a millisecond,
    in ``/dev/shm`` a few microseconds. The file is moved into the output folder by
    :meth:`finish` (also on success of a ``with`` block), so the folder never holds a
    half-written recorder; on failure the scratch copy is still moved, for diagnosis.
    """

    def __init__(self, final_path):
        self.final_path = Path(final_path)
        scratch_root = Path("/dev/shm")
        base = scratch_root if scratch_root.is_dir() and os.access(scratch_root, os.W_OK) else None
        self._dir = Path(tempfile.mkdtemp(prefix="t2t_", dir=base or self.final_path.parent))
        self.path = self._dir / self.final_path.name

    def finish(self):
        """Move the scratch file to its final path (no-op if it was never created)."""
        if self.path.exists():
            self.final_path.parent.mkdir(parents=True, exist_ok=True)
            shutil.move(str(self.path), str(self.final_path))
        shutil.rmtree(self._dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.finish()
        return False


class Recorder(om.SqliteRecorder):
    """``om.SqliteRecorder`` whose start-up lists the model's variables in linear time, and
    which can tell a progress log of every driver iteration and gradient it records.

    At start-up the recorder stores every variable in execution order. OpenMDAO builds that
    list (``System._get_vars_exec_order``) by testing every variable against every
    component's path: components x variables string tests, 22.5 s for the integrated case's
    2,600 components and 35,371 variables. This class gives the same list from one pass
    that groups the variables by their component (0.04 s there). The files it
    writes are those of ``om.SqliteRecorder``; ``tests/test_output.py`` checks the list
    against OpenMDAO's own, so an OpenMDAO upgrade that changes it fails there.
    """

    def __init__(self, filepath, on_iteration=None, on_derivatives=None, **kwargs):
        super().__init__(filepath, **kwargs)
        #: called with no argument after every recorded driver iteration (a model
        #: evaluation) and every recorded total derivative (a gradient), when given
        self.on_iteration = on_iteration
        self.on_derivatives = on_derivatives

    def record_iteration_driver(self, recording_requester, data, metadata):
        super().record_iteration_driver(recording_requester, data, metadata)
        if self.on_iteration is not None:
            self.on_iteration()

    def record_derivatives_driver(self, recording_requester, data, metadata):
        super().record_derivatives_driver(recording_requester, data, metadata)
        if self.on_derivatives is not None:
            self.on_derivatives()

    def startup(self, recording_requester, comm=None):
        system = _recorded_system(recording_requester)
        # an instance attribute shadows the method for this one call
        system._get_vars_exec_order = lambda **kw: vars_exec_order(system, **kw)
        try:
            super().startup(recording_requester, comm)
        finally:
            del system._get_vars_exec_order


def _recorded_system(requester):
    """The system whose variables a recorder attached to ``requester`` lists."""
    if isinstance(requester, om.Problem):
        return requester.model
    if isinstance(requester, Driver):
        return requester._problem().model
    if isinstance(requester, System):
        return requester
    return requester._system()  # a solver


def vars_exec_order(system, inputs=False, outputs=False, variables=None, local=False):
    """Variable names of ``system`` in execution order, as ``System._get_vars_exec_order``.

    Each component's variables in their declaration order (real inputs, real outputs,
    discrete inputs, discrete outputs), the components in execution order. A variable name
    cannot hold a dot, so its component is the path before its last dot.
    """
    if local or variables is not None or not system._subsystems_allprocs:
        return type(system)._get_vars_exec_order(system, inputs=inputs, outputs=outputs,
                                                 variables=variables, local=local)
    kinds = [k for k, wanted in (("input", inputs), ("output", outputs)) if wanted]
    names = chain(*(system._var_allprocs_abs2meta[k] for k in kinds),
                  *(system._var_allprocs_discrete[k] for k in kinds))
    owned = defaultdict(list)
    for name in names:
        owned[name.rpartition(".")[0]].append(name)
    return [name for path in system._allprocs_exec_order() for name in owned.get(path, ())]
