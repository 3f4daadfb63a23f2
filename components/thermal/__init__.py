"""Power and thermal management (APTMS) and fuel thermal management (FTMS) without their
exchangers: the air cycle and IPP, controllers, shared thermal elements, bleed conditioning,
what the systems cost the vehicle (ram drag, fan and pump power), their parameters and the
steady states of their states."""
