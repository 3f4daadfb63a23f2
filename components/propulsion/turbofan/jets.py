"""Forward-mode derivative arithmetic: numbers that carry their gradient.

:class:`Jet` holds a value array and its gradient with respect to the chosen variables and
propagates the gradient through arithmetic by the chain rule; :func:`jexp`, :func:`jlog`,
:func:`jsqrt` and the smooth :func:`hyperbolic_min` / :func:`hyperbolic_max` are its
elementary functions. Values may be complex (complex step).
"""

import numpy as np


def _dmul(d, c):
    return None if d is None else d * c


def _dsum(*terms):
    out = None
    for t in terms:
        if t is not None:
            out = t if out is None else out + t
    return out


class Jet:
    """A value array ``v`` (shape ``(n,)``) with its gradient ``d`` (shape ``(nv, n)``).

    ``d is None`` means a constant. Arithmetic propagates the gradient by the chain rule;
    values may be complex (complex step).
    """

    __slots__ = ("v", "d")
    __array_ufunc__ = None  # ndarray (op) Jet defers to Jet

    def __init__(self, v, d=None):
        self.v = v
        self.d = d

    def const(self):
        """The same value without gradient."""
        return Jet(self.v)

    def __add__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v + o.v, _dsum(self.d, o.d))
        return Jet(self.v + o, self.d)

    __radd__ = __add__

    def __sub__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v - o.v, _dsum(self.d, _dmul(o.d, -1.0)))
        return Jet(self.v - o, self.d)

    def __rsub__(self, o):
        return Jet(o - self.v, _dmul(self.d, -1.0))

    def __neg__(self):
        return Jet(-self.v, _dmul(self.d, -1.0))

    def __mul__(self, o):
        if isinstance(o, Jet):
            return Jet(self.v * o.v, _dsum(_dmul(self.d, o.v), _dmul(o.d, self.v)))
        return Jet(self.v * o, _dmul(self.d, o))

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Jet):
            r = 1.0 / o.v
            v = self.v * r
            return Jet(v, _dsum(_dmul(self.d, r), _dmul(o.d, -v * r)))
        return Jet(self.v / o, _dmul(self.d, 1.0 / o))

    def __rtruediv__(self, o):
        v = o / self.v
        return Jet(v, _dmul(self.d, -v / self.v))

    def __pow__(self, p):
        return Jet(self.v ** p, _dmul(self.d, p * self.v ** (p - 1)))


def jexp(x):
    v = np.exp(x.v)
    return Jet(v, _dmul(x.d, v))


def jlog(x):
    return Jet(np.log(x.v), _dmul(x.d, 1.0 / x.v))


def jsqrt(x):
    v = np.sqrt(x.v)
    return Jet(v, _dmul(x.d, 0.5 / v))


def hyperbolic_min(a, b, eps):
    """``(a + b - sqrt((a - b)**2 + eps**2)) / 2``: below min(a, b) by at most eps/2."""
    return 0.5 * (a + b - jsqrt((a - b) * (a - b) + eps * eps))


def hyperbolic_max(a, b, eps):
    """``(a + b + sqrt((a - b)**2 + eps**2)) / 2``: above max(a, b) by at most eps/2."""
    return 0.5 * (a + b + jsqrt((a - b) * (a - b) + eps * eps))


def _re(x):
    return np.real(x.v if isinstance(x, Jet) else x)
