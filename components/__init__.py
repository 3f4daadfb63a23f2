"""OpenMDAO components of the tip-to-tail model (installed as ``t2t_mdao.components``).

One package per subsystem of the aircraft, and the pieces they share:

========================  ================================================================
``vehicle/``              air vehicle (AVS): flight condition, drag polar, thrust required,
                          the segment profile, fuel accounting
``propulsion/``           propulsion (PS): the turbofan
``electrical/``           electrical power (REPS): generators and IPP share of the loads
``thermal/``              APTMS and FTMS without their exchangers: air cycle and IPP,
                          controllers, thermal elements, bleed conditioning, systems drag and
                          power, parameters, steady states
``hx/``                   the offset-strip-fin exchangers: geometry, correlations, sizing,
                          the transient and lumped mission models
``exergy/``               fuel exergy and the vehicle's exergy balance
``properties/``           fluids (air, PAO, JP-8) and cycle media
``mission_aggregates``    smooth maxima and integrals over the mission's phases
``smooth``                smooth, complex-step-safe max, clip and step functions
``constants``             physical constants and model-wide defaults
``parameters``            declared model parameters (``param``): units, range, description
``variables``             the registry of the variables the subsystems share (units, description)
========================  ================================================================
"""
