"""Exergy bookkeeping: the fuel's flow exergy and the vehicle's exergy balance."""
