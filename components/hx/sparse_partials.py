"""Bookkeeping of sparse analytic partials assembled from several contributions.

A component names each contribution to a partial ``(of, wrt)`` once in ``setup`` by its
row and column index arrays; in ``compute_partials`` it supplies the values of each
contribution (any shape broadcastable to the index arrays). Repeated (row, col) pairs are
summed. This keeps the declared sparsity exact and the value code readable.
"""

import numpy as np


class SparsePartials:
    """Collects ``(rows, cols)`` contributions per ``(of, wrt)`` and assembles the values."""

    def __init__(self):
        self._terms = {}
        self._maps = {}

    def add(self, of, wrt, tag, rows, cols):
        """Register contribution ``tag`` of ``d of / d wrt`` at ``(rows, cols)``."""
        rows, cols = np.broadcast_arrays(np.asarray(rows, dtype=int), np.asarray(cols, dtype=int))
        terms = self._terms.setdefault((of, wrt), {})
        if tag in terms:
            raise ValueError(f"contribution {tag!r} of ({of}, {wrt}) registered twice")
        terms[tag] = (rows.shape, rows.ravel(), cols.ravel())

    def declare(self, comp):
        """Declare every collected partial on ``comp`` with its exact sparsity."""
        for (of, wrt), terms in self._terms.items():
            rows = np.concatenate([r for _, r, _ in terms.values()])
            cols = np.concatenate([c for _, _, c in terms.values()])
            # the (row, col) pairs in row-major order, as one integer key each (a 1-D unique
            # is an order of magnitude faster than np.unique(..., axis=1) on the pairs)
            ncols = int(cols.max()) + 1 if cols.size else 1
            keys, inverse = np.unique(rows * ncols + cols, return_inverse=True)
            self._maps[(of, wrt)] = (inverse.ravel(), keys.size)
            comp.declare_partials(of, wrt, rows=keys // ncols, cols=keys % ncols)

    def assemble(self, partials, values):
        """Set every declared partial from ``values[(of, wrt)][tag]`` arrays."""
        for key, terms in self._terms.items():
            inverse, npairs = self._maps[key]
            vals = values.get(key, {})
            missing = set(terms) - set(vals)
            if missing:
                raise KeyError(f"no values for {sorted(missing)} of partial {key}")
            data = np.concatenate([np.broadcast_to(vals[tag], shape).ravel()
                                   for tag, (shape, _, _) in terms.items()])
            if np.iscomplexobj(data):
                out = (np.bincount(inverse, weights=data.real, minlength=npairs)
                       + 1j * np.bincount(inverse, weights=data.imag, minlength=npairs))
            else:
                out = np.bincount(inverse, weights=data, minlength=npairs)
            partials[key] = out


class PartialValues(dict):
    """``values[(of, wrt)][tag] = array`` with a short setter ``put(of, wrt, tag, array)``."""

    def put(self, of, wrt, tag, val):
        self.setdefault((of, wrt), {})[tag] = val
