"""Electrical power subsystem (REPS): who supplies the electrical loads (generators, IPP)."""
