"""Air vehicle subsystem (AVS): the point-mass vehicle on its drag polar, the prescribed
segment profile and the fuel accounting."""
