"""Prescribed signals that ramp linearly across a mission segment (altitude, Mach, duty loads)."""

import numpy as np
import openmdao.api as om

from t2t_mdao.components.variables import SHARED_VARIABLES, add_shared_output


class SegmentProfile(om.ExplicitComponent):
    """Signals ``y(t) = y_start + (y_end - y_start) t_phase / duration`` and their rates.

    Mission segments are linear ramps in altitude and Mach (docs/model.md §3.1), and the
    duty-cycle tables are given at segment boundaries, so every prescribed signal is linear
    within a phase: it is exact in any collocation and continuous across phases.

    Inputs
    ------
    t_phase : (nn,), s, time since the start of the phase

    Outputs
    -------
    <name> : (nn,), in the signal's units
    <name>_rate : (nn,), signal units per second

    Options
    -------
    num_nodes : int
    duration : float, s, duration of the segment
    signals : dict
        ``{name: (start, end, units, description)}``. A signal named as a shared variable
        (``h``, ``mach``: components/variables.py) is declared with the registry's
        description and must be in its units.
    """

    def initialize(self):
        self.options.declare("num_nodes", types=int, desc="number of time nodes")
        self.options.declare("duration", types=float, desc="segment duration, s")
        self.options.declare("signals", types=dict, desc="{name: (start, end, units, desc)}")

    def setup(self):
        nn = self.options["num_nodes"]
        ar = np.arange(nn)
        self.add_input("t_phase", val=np.zeros(nn), units="s", desc="time since phase start")
        for name, (y0, y1, units, desc) in self.options["signals"].items():
            rate_units = "1/s" if units is None else f"{units}/s"
            if name in SHARED_VARIABLES:
                if units != SHARED_VARIABLES[name].units:
                    raise ValueError(f"{self.msginfo}: signal {name!r} in {units!r}; the shared "
                                     f"variable is in {SHARED_VARIABLES[name].units!r}")
                add_shared_output(self, name, val=y0 * np.ones(nn))
            else:
                self.add_output(name, val=y0 * np.ones(nn), units=units, desc=desc)
            self.add_output(f"{name}_rate", val=np.zeros(nn), units=rate_units,
                            desc=f"rate of change of {desc}")
            slope = (y1 - y0) / self.options["duration"]
            if slope != 0.0:
                self.declare_partials(name, "t_phase", rows=ar, cols=ar, val=slope)

    def compute(self, inputs, outputs):
        dur = self.options["duration"]
        for name, (y0, y1, _, _) in self.options["signals"].items():
            slope = (y1 - y0) / dur
            outputs[name] = y0 + slope * inputs["t_phase"]
            outputs[f"{name}_rate"] = slope
