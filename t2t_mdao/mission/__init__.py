"""The mission as a dymos problem: the ODE of the whole aircraft, the trajectory of 12
phases, the thermal systems' assembly into the ODE, the pre-mission exchanger sizing, the
phases' solvers, the states' initial values and the problem builders."""
