"""Post-processing: plots and HTML reports of runs and sizing studies, and the comparison of
runs."""
