"""Errors that reach the user.

:class:`UserInputError` is a mistake in what the user asked for (a case file, a command-line
value, a design point): the CLI prints its one-line message and exits with status 2,
before anything is written. :class:`PhysicalDomainError` is a run whose physics leaves the
model's domain (the fuel runs out, a temperature leaves its fluid's property fit): also
status 2, with the cause and the case field to change. :class:`Interrupted` is SIGINT or
SIGTERM (status 130 or 143).
"""

import signal

from openmdao.core.analysis_error import AnalysisError


class UserInputError(ValueError):
    """Bad user input; the message names the field and the allowed range."""

    exit_code = 2


class PhysicalDomainError(UserInputError, AnalysisError):
    """A converged solution outside the model's physical domain.

    A user error (exit status 2: the case asks for a mission the model cannot fly, the
    message names the cause and the field) and an ``om.AnalysisError``, so that an optimizer
    whose iterate leaves the domain backs off instead of stopping.
    """


class Interrupted(KeyboardInterrupt):
    """The run was stopped by a signal (SIGINT or SIGTERM); ``exit_code`` is 128 + signal."""

    def __init__(self, signum):
        self.signum = signum
        self.exit_code = 128 + signum
        super().__init__(signal.Signals(signum).name)
