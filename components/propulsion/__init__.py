"""Propulsion subsystem (PS): the two-spool mixed-flow turbofan."""
