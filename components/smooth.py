"""Smooth, complex-step-safe elementary functions: smooth max, clip, step, floor and cap.

Every function is vectorized, returns its value together with its analytic derivative (but
:func:`sigmoid`, the derivative of :func:`softplus`: its value only), and is complex-step
safe (no ``abs``, ``max`` or branches on values; ``np.where`` only on the real part, with
both branches analytic).
"""

import numpy as np


def _real(x):
    return np.real(x) if np.iscomplexobj(x) else x


def sigmoid(z):
    """The logistic function ``1/(1 + exp(-z))`` as ``(1 + tanh(z/2))/2``: complex-step safe,
    no overflow."""
    return 0.5 * (1.0 + np.tanh(0.5 * z))


def softplus(x, width):
    """``width ln(1 + exp(x/width))`` (a smooth ``max(x, 0)``) and its derivative."""
    z = np.asarray(x) / width
    pos = _real(z) > 0.0
    zn = np.where(pos, -z, z)  # argument of exp is always <= 0 in real part: no overflow
    e = np.exp(zn)
    val = width * (np.where(pos, z, 0.0 * z) + np.log1p(e))
    sig = np.where(pos, 1.0 / (1.0 + e), e / (1.0 + e))
    return val, sig


def smooth_clip(x, lo, hi, width):
    """Smooth clipping of ``x`` to ``[lo, hi]``: ``lo + sp(x - lo) - sp(x - hi)``.

    ``sp`` is :func:`softplus` of the given ``width``. The result lies strictly inside
    ``(lo, hi)``, differs from ``x`` by less than ``width exp(-d/width)`` at a distance ``d``
    from both limits, and its slope falls smoothly from 1 to 0 over a few ``width`` at each
    limit. Returns ``(value, d value/dx)``.
    """
    a, da = softplus(x - lo, width)
    b, db = softplus(x - hi, width)
    return lo + a - b, da - db


def smooth_max(x, floor, width):
    """Smooth ``max(x, floor)`` from above: ``floor + sp(x - floor)`` (always >= both)."""
    a, da = softplus(x - floor, width)
    return floor + a, da


def smooth_step(t, t_step, width):
    """``0.5 (1 + tanh((t - t_step)/width))`` and its derivative (a C-infinity step)."""
    th = np.tanh((t - t_step) / width)
    return 0.5 * (1.0 + th), 0.5 * (1.0 - th**2) / width


def smooth_floor(x, floor, p):
    """``(x^p + floor^p)^(1/p)`` for x >= 0 (a smooth ``max(x, floor)`` from above, the
    p-norm), and its derivative."""
    s = x**p + floor**p
    val = s ** (1.0 / p)
    return val, x ** (p - 1.0) * s ** (1.0 / p - 1.0)


def smooth_cap(x, cap, p):
    """Smooth ``min(x, cap)`` for x, cap > 0: ``x / (1 + (x/cap)^p)^(1/p)``, and its
    derivatives with respect to x and cap.

    It tends to ``cap`` for ``x >> cap``; with p = 8 it differs from x by 2e-6 relative at
    ``x = cap/4``.
    """
    r = (x / cap) ** p
    s = 1.0 + r
    val = x * s ** (-1.0 / p)
    dx = s ** (-1.0 / p) - r * s ** (-1.0 / p - 1.0)
    dcap = r * s ** (-1.0 / p - 1.0) * x / cap
    return val, dx, dcap


def hyperbolic_max(a, b, width):
    """``0.5 (a + b + sqrt((a - b)^2 + w^2))`` (above ``max(a, b)`` by at most ``w/2``) and
    its derivatives with respect to a and b."""
    d = a - b
    r = np.sqrt(d * d + width * width)
    return 0.5 * (a + b + r), 0.5 * (1.0 + d / r), 0.5 * (1.0 - d / r)
