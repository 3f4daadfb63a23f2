"""Thermophysical properties: the working fluids (air, PAO, JP-8) and the media of the
thermal cycles (enthalpy, entropy and their inverses)."""
