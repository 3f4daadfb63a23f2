"""Output folders and files of a run: created only after the inputs are validated, swapped
into place only when the run succeeds (:class:`RunFolder`)."""

import ctypes
import json
import os
import shutil
import signal
import tempfile
import threading
import traceback
from collections import defaultdict
from contextlib import contextmanager
from itertools import chain
from pathlib import Path

import numpy as np
import openmdao.api as om
from openmdao.core.driver import Driver
from openmdao.core.system import System

from t2t_mdao.errors import Interrupted, UserInputError

#: Where runs write by default, relative to the current folder.
REPORTS_DIR = Path("reports")

#: The results file that marks each kind of output folder, by the command that writes it,
#: in the order they are looked for (an optimization's folder also holds a summary.json).
FOLDER_KINDS = {"optimize": "optimization.json", "run": "summary.json",
                "size-hx": "hx_sizing.json", "hx-transient": "hx_transient_study.json",
                "compare": "comparison.json", "doe": "doe.json"}
#: What writes each kind of folder, for messages.
_WRITERS = {"optimize": "`t2t optimize`", "run": "`t2t run`", "size-hx": "`t2t size-hx`",
            "hx-transient": "the transient HX study", "compare": "`t2t compare`",
            "doe": "`t2t doe`"}
#: The longest name of one folder or file, bytes (POSIX NAME_MAX of the usual file systems).
NAME_MAX = 255
#: The signals a run stops on cleanly (:func:`stop_on_signals`).
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def folder_kind(path):
    """Which command wrote the folder ``path``: a key of :data:`FOLDER_KINDS`, ``None`` for
    a folder that is missing or empty, ``""`` for one that holds other files."""
    path = Path(path)
    if not path.is_dir() or not any(path.iterdir()):
        return None
    return next((kind for kind, marker in FOLDER_KINDS.items() if (path / marker).is_file()), "")


@contextmanager
def signals_blocked():
    """Hold SIGINT and SIGTERM back while a block moves files into place (they are delivered
    when it ends), so that a signal never leaves a folder half moved."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


@contextmanager
def stop_on_signals():
    """Turn SIGINT and SIGTERM into :class:`~t2t_mdao.errors.Interrupted` inside the block, so
    that a stopped run unwinds like a failed one: scratch files removed, earlier results
    kept (:class:`RunFolder`), exit status 128 + signal (the CLI)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def _raise(signum, frame):
        raise Interrupted(signum)

    old = {s: signal.signal(s, _raise) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


def _pid_alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale(folder, prefix):
    """Remove the entries ``<prefix><pid>-...`` of ``folder`` whose process has died: what a
    killed run (SIGKILL, a power cut) could not clean up itself."""
    try:
        entries = list(Path(folder).glob(f"{prefix}*"))
    except OSError:
        return
    for entry in entries:
        pid = entry.name[len(prefix):].split("-", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _pid_alive(int(pid)):
            shutil.rmtree(entry, ignore_errors=True)


def _exchange(a, b):
    """Swap two paths in one step (Linux ``renameat2(RENAME_EXCHANGE)``); False where the
    system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


def _remove(path):
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


class RunFolder:
    """The output folder of a command, written so that no failure loses a result.

    The command writes into a staging folder beside the final one (``.<name>.partial-<pid>-
    <random>/``, :attr:`path`). When the block ends without an exception the staging folder
    takes the final folder's place in one rename (the earlier results, if any, are removed
    after it); when it ends with one (an error, SIGINT, SIGTERM) the final folder is left as
    it was and what was written, with ``error.log`` (message and traceback), is kept as
    ``<name>.failed/`` beside it, named by the exception's ``failed_folder``.

    The folder is checked when the object is made, before any work: ``--out ''``, a file, a
    path under a file, an over-long name, the working folder itself, a folder of other
    files, or one holding another command's results are refused with a one-line
    :class:`~t2t_mdao.errors.UserInputError` naming ``option``.

    Parameters
    ----------
    out : path-like or None
        The folder asked for; ``reports/<default>/`` when None.
    default : str
        The default folder's name (a case name or ``hx_<id>``: checked by the case loaders).
    kind : str
        The command writing it, a key of :data:`FOLDER_KINDS`: a folder that holds another
        kind of results is refused.
    option : str
        How the user gave ``out``, for messages.
    """

    def __init__(self, out, default, kind, option="--out"):
        self.kind = kind
        self.option = option
        self.final = self._checked(out, default)
        self.failed = self.final.with_name(self.final.name + ".failed")
        self.path = None

    def _error(self, shown, text):
        return UserInputError(f"{self.option} {shown} {text}")

    def _checked(self, out, default):
        if out is not None and not str(out).strip():
            raise UserInputError(f"{self.option} {str(out)!r} is empty; allowed: a folder path")
        shown = repr(str(out)) if out is not None else f"(default {REPORTS_DIR / default})"
        path = Path(os.path.abspath(out if out is not None else REPORTS_DIR / default))
        long = next((p for p in path.parts if len(os.fsencode(p)) > NAME_MAX), None)
        if long is not None:
            raise self._error(shown, f"has a name of {len(os.fsencode(long))} bytes; allowed "
                                     f"at most {NAME_MAX}")
        ancestor = path
        while not ancestor.exists() and ancestor != ancestor.parent:
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            where = "is a file" if ancestor == path else f"lies under the file {ancestor}"
            raise self._error(shown, f"{where}; allowed: a folder")
        cwd = Path.cwd()
        if path == cwd or path in cwd.parents:
            raise self._error(shown, "is the working folder or contains it; allowed: a folder "
                                     "of its own, e.g. reports/<name>")
        kind = folder_kind(path)
        if kind == "":
            raise self._error(shown, f"holds files that t2t did not write; allowed: a new or "
                                     f"empty folder, or one written by {_WRITERS[self.kind]}")
        if kind is not None and kind != self.kind:
            raise self._error(shown, f"holds the results of {_WRITERS[kind]}, which "
                                     f"{_WRITERS[self.kind]} would replace; allowed: a new or "
                                     f"empty folder, or one written by {_WRITERS[self.kind]}")
        return path

    def __enter__(self):
        parent, prefix = self.final.parent, f".{self.final.name}.partial-"
        try:
            parent.mkdir(parents=True, exist_ok=True)
            remove_stale(parent, prefix)
            self.path = Path(tempfile.mkdtemp(prefix=f"{prefix}{os.getpid()}-", dir=parent))
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(self.path, 0o777 & ~umask)  # mkdtemp makes it private: as mkdir would
        except OSError as exc:
            raise UserInputError(f"{self.option} {str(self.final)!r} cannot be written: "
                                 f"{exc.strerror or exc}") from None
        return self

    def __exit__(self, exc_type, exc, tb):
        with signals_blocked():
            if exc_type is None:
                self._commit()
            else:
                self._keep_failure(exc, tb)
        return False

    def _commit(self):
        if self.final.is_dir():
            if _exchange(self.path, self.final):
                shutil.rmtree(self.path)  # now the earlier results
            else:
                old = self.final.with_name(f".{self.final.name}.old-{os.getpid()}")
                os.rename(self.final, old)
                os.rename(self.path, self.final)
                shutil.rmtree(old)
        else:
            os.rename(self.path, self.final)
        if self.failed.exists():  # an earlier attempt's failure, out of date now
            _remove(self.failed)

    def _keep_failure(self, exc, tb):
        if not any(self.path.iterdir()):  # nothing written yet: nothing to keep
            shutil.rmtree(self.path, ignore_errors=True)
            return
        text = "".join(traceback.format_exception(type(exc), exc, tb))
        (self.path / "error.log").write_text(f"{type(exc).__name__}: {exc}\n\n{text}")
        _remove(self.failed)
        os.rename(self.path, self.failed)
        try:
            exc.failed_folder = self.failed
        except AttributeError:
            pass


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        return obj.item()
    if isinstance(obj, Path):
        return str(obj)
    return obj


def atomic_write_text(path, text):
    """Write ``text`` through a temporary file, so a reader never sees half a file."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def atomic_write_json(path, data):
    """Write ``data`` as JSON through a temporary file, so a reader never sees half a file."""
    atomic_write_text(path, json.dumps(_jsonable(data), indent=2) + "\n")


def read_json_object(path, what, required=()):
    """The JSON object (dict) in file ``path``, with the keys ``required``.

    Any failure (missing or unreadable file, not UTF-8, not JSON, not an object, a key
    missing) is a one-line :class:`~t2t_mdao.errors.UserInputError` naming the file and
    ``what`` it should be (e.g. "a summary.json written by `t2t run`").
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UserInputError(f"{path} does not exist; allowed: {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserInputError(f"{path} cannot be read ({_reason(exc)}); allowed: {what}") from None
    except json.JSONDecodeError as exc:
        raise UserInputError(f"{path} is not valid JSON ({exc.msg} at line {exc.lineno}); "
                             f"allowed: {what}") from None
    if not isinstance(data, dict):
        raise UserInputError(f"{path} holds a JSON {type(data).__name__}, not an object; "
                             f"allowed: {what}")
    missing = [k for k in required if k not in data]
    if missing:
        raise UserInputError(f"{path} lacks the key {missing[0]!r}; allowed: {what}")
    return data


def open_case_reader(path, what):
    """``om.CaseReader`` of a recorder file; a missing, empty or corrupt file is a one-line
    :class:`~t2t_mdao.errors.UserInputError` naming it."""
    path = Path(path)
    if not path.is_file():
        raise UserInputError(f"{path} does not exist; allowed: {what}")
    try:
        return om.CaseReader(str(path))
    except Exception as exc:  # sqlite3.DatabaseError, OpenMDAO's format checks, ...
        raise UserInputError(f"{path} is not a readable OpenMDAO recorder ({_reason(exc)}); "
                             f"allowed: {what}") from None


def _reason(exc):
    return " ".join(str(getattr(exc, "strerror", None) or exc).split()) or type(exc).__name__


class ScratchFile:
    """A file written in fast scratch space and moved to its final place when done.

    SQLite recorders commit every case; on a disk each commit costs about a millisecond,
    in ``/dev/shm`` a few microseconds. The file is moved to ``final_path`` by :meth:`finish`
    (also when a ``with`` block ends, with or without an exception: inside a
    :class:`RunFolder` a failed run's partial recorder so lands in ``<out>.failed/``), and
    the scratch space is always emptied. Scratch folders are named ``t2t_<pid>-...``: those
    of processes that died without cleaning up (SIGKILL) are removed by the next run.
    """

    PREFIX = "t2t_"

    def __init__(self, final_path):
        self.final_path = Path(final_path)
        scratch_root = Path("/dev/shm")
        base = scratch_root if scratch_root.is_dir() and os.access(scratch_root, os.W_OK) else None
        if base is not None:
            remove_stale(base, self.PREFIX)
        self._dir = Path(tempfile.mkdtemp(prefix=f"{self.PREFIX}{os.getpid()}-",
                                          dir=base or self.final_path.parent))
        self.path = self._dir / self.final_path.name

    def finish(self):
        """Move the scratch file to its final path (if it was created) and remove the
        scratch folder."""
        with signals_blocked():
            try:
                if self.path.exists():
                    self.final_path.parent.mkdir(parents=True, exist_ok=True)
                    shutil.move(str(self.path), str(self.final_path))
            finally:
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
