"""Thermodynamic helpers shared by the transient and lumped exchanger models.

The exchanger models need enthalpy and entropy *differences* between neighbouring cells
(a few kelvin apart) and the sign-definite "mixing" function

    Phi(T_u, T) = (h(T_u) - h(T)) / T - (s(T_u) - s(T))
                = integral_T^T_u c_p(T') (1/T - 1/T') dT'  >= 0,

the entropy generated per unit mass when a stream at ``T_u`` is mixed into a well-mixed
volume at ``T`` (Gibbs inequality). Subtracting absolute enthalpies and entropies (taken
relative to 298.15 K by
:mod:`~t2t_mdao.components.properties.fluids`) loses about eight digits when ``T_u - T`` is 1e-6 K,
so that a tiny positive ``Phi`` could come out negative. Here ``c_p`` of every fluid of
:mod:`~t2t_mdao.components.properties.fluids` is written exactly as a polynomial
``c_p = sum_i b_i theta**i`` in
``theta = T / T_REF`` (degree 4 for air, 1 for the liquids, found by sampling ``fluid.cp``
and verified), which gives closed forms free of cancellation:

    h(T_a) - h(T_b) = T_REF (theta_a - theta_b) sum_i b_i/(i+1) sum_m theta_a**m theta_b**(i-m)
    Phi = sum_i b_i theta**i phi_i(x),  x = (T_u - T)/T,
    phi_0 = x - ln(1 + x),  phi_i = sum_{k=2}^{i+1} C(i-1, k-2)/k x**k  (i >= 1).

Everything is complex-step safe (branches chosen on real parts).
"""

import weakref
from math import comb

import numpy as np

from t2t_mdao.components.properties.fluids import T_REF, Fluid, get_fluid

_POLY_DEGREE_MAX = 4


def resolve_fluid(fluid):
    """Return the :class:`~fluids.Fluid` named ``fluid`` (or ``fluid`` itself if it is one)."""
    if isinstance(fluid, Fluid):
        return fluid
    if isinstance(fluid, str):
        return get_fluid(fluid)
    raise TypeError(f"a fluid must be a name or a Fluid instance, not {fluid!r}")


def fluid_label(fluid):
    """Short name of a fluid (for messages and variable descriptions)."""
    return resolve_fluid(fluid).name


#: c_p coefficients of each fluid object met so far (weakly held: a fluid's entry goes with it).
_POLY_CACHE = weakref.WeakKeyDictionary()


def cp_polynomial(fluid):
    """Coefficients ``b`` of ``c_p(T) = sum_i b_i (T/T_REF)**i`` (J/(kg K)) of a fluid.

    Found by interpolating ``fluid.cp`` at Chebyshev points of its validity range (lowest
    degree that reproduces it to 1e-12 relative at 17 other points).

    Raises
    ------
    ValueError
        If ``fluid.cp`` is not a polynomial of degree <= 4 in T.
    """
    fluid = resolve_fluid(fluid)
    if fluid in _POLY_CACHE:
        return _POLY_CACHE[fluid]
    lo, hi = fluid.T_min / T_REF, fluid.T_max / T_REF
    check = np.linspace(lo, hi, 17)
    ref = np.asarray(fluid.cp(check * T_REF)[0], dtype=float) * np.ones(check.size)
    err = np.inf
    for deg in range(_POLY_DEGREE_MAX + 1):  # lowest degree that reproduces c_p
        npts = deg + 1
        cheb = np.cos(np.pi * (np.arange(npts) + 0.5) / npts)
        theta = 0.5 * (lo + hi) + 0.5 * (hi - lo) * cheb
        cp = np.asarray(fluid.cp(theta * T_REF)[0], dtype=float) * np.ones(npts)
        b = np.linalg.solve(np.vander(theta, npts, increasing=True), cp)
        err = np.max(np.abs(np.vander(check, npts, increasing=True) @ b - ref) / np.abs(ref))
        if err < 1e-12:
            break
    else:
        raise ValueError(f"c_p of fluid '{fluid.name}' is not a polynomial of degree <= "
                         f"{_POLY_DEGREE_MAX} in T (fit error {err:.2e}); the exchanger "
                         f"models need one")
    _POLY_CACHE[fluid] = b
    return b


def cp_polynomials(fluids):
    """The coefficients of several fluids side by side: ``(n_coef, n_fluids)``, each column
    :func:`cp_polynomial` of one fluid padded with zeros to the highest degree (the padding
    adds exact zeros, so the values are those of each fluid's own polynomial).

    With it :func:`cp_value` and :func:`enthalpy_change` evaluate all the streams of an
    exchanger at once on temperatures of shape ``(..., n_fluids)``.
    """
    polys = [cp_polynomial(f) for f in fluids]
    B = np.zeros((max(b.size for b in polys), len(polys)))
    for x, b in enumerate(polys):
        B[:b.size, x] = b
    return B


def cp_value(b, T):
    """``c_p`` and ``d c_p / dT`` from the polynomial coefficients ``b``.

    ``b`` is one fluid's ``(n_coef,)`` (:func:`cp_polynomial`) or several fluids'
    ``(n_coef, n_fluids)`` (:func:`cp_polynomials`, broadcast along the last axis of ``T``).
    """
    th = T / T_REF
    val = np.zeros_like(th) + b[-1]
    der = np.zeros_like(th)
    for bi in b[-2::-1]:
        der = der * th + val
        val = val * th + bi
    return val, der / T_REF


def enthalpy_difference(b, T_a, T_b):
    """``h(T_a) - h(T_b)`` in J/kg without cancellation (``b`` as in :func:`cp_value`)."""
    ta, tb = T_a / T_REF, T_b / T_REF
    # sum_i b_i/(i+1) * (ta**(i+1) - tb**(i+1)) / (ta - tb)
    s = np.zeros_like(ta + tb)
    pa = np.ones_like(s)  # ta**m
    # q_i = sum_{m=0}^{i} ta**m tb**(i-m), built recursively: q_i = tb q_{i-1} + ta**i
    q = np.ones_like(s)
    for i, bi in enumerate(b):
        if i > 0:
            pa = pa * ta
            q = q * tb + pa
        s = s + bi / (i + 1) * q
    return (T_a - T_b) * s


def enthalpy_change(b, T_a, T_b):
    """``h(T_a) - h(T_b)`` in J/kg without cancellation, and its derivatives.

    Returns
    -------
    dh, d_dTa, d_dTb : arrays
        ``d_dTa = c_p(T_a)``, ``d_dTb = -c_p(T_b)``.
    """
    return enthalpy_difference(b, T_a, T_b), cp_value(b, T_a)[0], -cp_value(b, T_b)[0]


def x_minus_log1p(x):
    """``x - ln(1 + x)`` (>= 0), accurate for small x, and its derivative ``x/(1 + x)``."""
    small = np.abs(np.real(x)) < 0.05
    xs = np.where(small, x, 0.0)
    ser = np.zeros_like(xs)
    for k in range(18, 1, -1):  # Horner form of sum_{k=2}^{18} (-1)**k x**k / k
        ser = (ser + (-1.0) ** k / k) * xs
    ser = ser * xs
    xl = np.where(small, 0.5, x)
    val = np.where(small, ser, xl - np.log1p(xl))
    return val, x / (1.0 + x)


def mixing_entropy(b, T_u, T):
    """Sign-definite ``Phi(T_u, T)`` in J/(kg K) (module docstring) and its derivatives
    (``b`` as in :func:`cp_value`: one fluid's or several side by side).

    Returns
    -------
    phi, d_dTu, d_dT : arrays
        ``d_dTu = c_p(T_u) (1/T - 1/T_u)``, ``d_dT = -(h(T_u) - h(T)) / T**2``.
    """
    x = (T_u - T) / T
    th = T / T_REF
    phi0, _ = x_minus_log1p(x)
    val = b[0] * phi0
    thp = np.ones_like(th)
    for i in range(1, len(b)):
        thp = thp * th
        poly = np.zeros_like(x)
        for k in range(i + 1, 1, -1):
            poly = (poly + comb(i - 1, k - 2) / k) * x
        val = val + b[i] * thp * poly * x
    dh, cpu, _ = enthalpy_change(b, T_u, T)
    return val, cpu * (1.0 / T - 1.0 / T_u), -dh / T**2
