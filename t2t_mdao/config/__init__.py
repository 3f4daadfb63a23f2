"""Case files and data: the schema machinery, mission and sizing case loading, the shipped
data tables and their readers, the generic drag polar."""
