"""The physical domain of a mission: limits every converged phase is checked against.

A Newton iterate may leave the model's domain on its way (the property fits extrapolate
smoothly, the fuel state may dip below zero), but a converged phase must not: a mission
whose fuel runs out, or whose exchanger outlets leave their fluid's property fit, is not a
result. Each subsystem's builder declares its limits
(:meth:`~t2t_mdao.mission.builders.SubsystemBuilder.domain_limits`); the phase solver
checks them after every converged phase solve (:class:`~t2t_mdao.mission.solvers.
PhaseNewton` ``after_solve``), so that the run ends at the phase where the physics leaves
its domain, with the cause and the case field to change, instead of a solver failure some
phases later. The error is a :class:`~t2t_mdao.errors.PhysicalDomainError`: exit status 2 in
a run, a backed-off iterate in an optimization.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from t2t_mdao.errors import PhysicalDomainError


@dataclass(frozen=True)
class DomainLimit:
    """A bound of one timeseries output of every converged phase.

    Parameters
    ----------
    series : str
        Timeseries output of the phase (``m_fuel``, ``hx1_T_out``).
    units : str or None
        Units of ``lo`` and ``hi`` (None: a dimensionless output).
    lo, hi : float or None
        The allowed range (inclusive; None: unbounded on that side).
    what : str
        What the output is, for the message ("fuel on board").
    remedy : str
        What the user can change, naming the case field.
    column : int or None
        The column of a (nodes, n) output to check (None: all of it).
    """

    series: str
    units: Optional[str]
    lo: float = None
    hi: float = None
    what: str = ""
    remedy: str = ""
    column: int = None

    @property
    def unit_text(self):
        """`` K`` after a value, nothing for a dimensionless output."""
        return f" {self.units}" if self.units else ""

    def range_text(self):
        """The allowed range as text (``>= 0 kg``, ``220 to 420 K``)."""
        if self.lo is not None and self.hi is not None:
            return f"{self.lo:g} to {self.hi:g}{self.unit_text}"
        if self.lo is not None:
            return f">= {self.lo:g}{self.unit_text}"
        return f"<= {self.hi:g}{self.unit_text}"

    def violation(self, values):
        """Index of the first node that violates the limit (non-finite values do), or None."""
        v = np.real(np.asarray(values))
        v = v.reshape(v.shape[0], -1)
        v = v[:, self.column] if self.column is not None else v
        bad = ~np.isfinite(v)
        if self.lo is not None:
            bad |= v < self.lo
        if self.hi is not None:
            bad |= v > self.hi
        bad = bad.reshape(bad.shape[0], -1).any(axis=1)
        return int(np.argmax(bad)) if bad.any() else None


def check_phase(phase, segment, limits):
    """Raise :class:`~t2t_mdao.errors.PhysicalDomainError` at the first limit a converged
    phase violates.

    Parameters
    ----------
    phase : dymos.Phase
        The solved phase (its timeseries outputs current).
    segment : Segment
        Its mission segment, for the message.
    limits : sequence of DomainLimit
    """
    time = None
    for limit in limits:
        values = phase.get_val(f"timeseries.{limit.series}", units=limit.units)
        k = limit.violation(values)
        if k is None:
            continue
        if time is None:
            time = np.real(phase.get_val("timeseries.time", units="s")).ravel()
        row = np.real(np.asarray(values)).reshape(len(time), -1)[k]
        value = row[limit.column] if limit.column is not None else row.flat[0]
        raise PhysicalDomainError(
            f"the mission leaves the model's domain in segment {segment.index} "
            f"({segment.description}) at t = {time[k]:.0f} s: {limit.what} = {value:.6g}"
            f"{limit.unit_text}, allowed {limit.range_text()}; {limit.remedy}")
