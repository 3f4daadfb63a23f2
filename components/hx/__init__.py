"""Compact offset-strip-fin heat exchangers: passage geometry, the Manglik-Bergles and
film-coefficient correlations, design-point sizing, and the two mission models (transient
multi-node and the original's lumped model)."""
