"""Single-spring model of a 3x3 tessellation (SM Sec. VI.A): the elastic energy E_S.

The hinge at the far end of side c_1 of slit C_1 is cut and its two halves are joined by a
zero-length spring of stiffness ``k_S``.  The remaining mechanism (eight panels, slits C_2,
C_3, C_4 intact) has one degree of freedom, ``x = cos(beta_1)``.  Going around the loop
(``alpha_i = pi - beta_{i+1}`` at every intact shared hinge, eq:supp-cosalphai)::

    beta_1 -> beta_4 = gbar_4-angle(pi - beta_1) -> beta_3 -> beta_2,
    alpha_hat_1 = pi - beta_2,   i.e.  cos(alpha_hat_1) = -g_2 o g_3 o g_4 (cos beta_1)

(the sign: SM eq:cosc1hatsk prints ``alpha_hat_1 = arccos[g_2 o g_3 o g_4(cos beta_1)]``,
which is ``pi - alpha_hat_1``; see ``proofs/spring.py``).  In slit C_1 the triangle
``F2 X1 X2`` (sides a_1, d_1, angle alpha_hat_1) gives the diagonal ``q_1`` (eq:cosq1sk) and
``beta_1^L``; ``beta_1^R = beta_1 - beta_1^L`` and the triangle ``X1 F1 X2`` gives the distance
``c_hat_1 = |F1 X2|`` between the hinge halves (eq:cosc1hat, eq:cosc1hatsk).  The free
panel turns about its remaining hinge until the spring is shortest, so
``Delta_S = |c_1 - c_hat_1|`` and ``E_S = (k_S/2)(c_1 - c_hat_1)^2``.

Numerics (stable as K -> 0, continuous at K = 0): every spherical cosine rule is used in
haversine form with scaled functions ``sK(l) = sin(l sqrt K)/sqrt K``,
``H(l) = 2 sin^2(l sqrt K / 2)/K`` (planar limits ``l`` and ``l^2/2``), and triangle angles
come from the half-angle formula ``tan(theta/2) = sqrt(sK(s-p) sK(s-q)/(sK(s) sK(s-o)))``.  The
only cancellation left is the difference ``c_1 - c_hat_1`` itself (for Moebius slits it is
``O(K L^3)``); with ``dps`` the working precision is raised by ``log10(1/(K L^2))`` digits
so that the result keeps ``dps`` relative digits (away from the zeros of E_S).  In float64
the absolute error of ``c_1 - c_hat_1`` is about ``1e-16 L`` inside the domain; it grows like
``1e-16 L / sin(beta_1)`` near ``x = +-1`` (``beta_1 = acos(x)`` is ill-conditioned there)
and like ``sqrt(1e-16) L`` next to ``c_r``, where an opening angle reaches pi and the loop
has a square-root singularity -- use ``dps`` there.
"""
from __future__ import annotations

import math

import numpy as np

from numeric.input.numbers import eval_exact, real_input_float, real_input_mp
from numeric.input.precision import result, working
from numeric.slits.common import _dps, _exact_arg

__all__ = ["single_spring_energy", "spring_elongation", "alpha1_hat", "spring_state"]


class _Float:
    """The slice of the mpmath context API used here, in IEEE float64."""

    pi = math.pi
    one = 1.0
    zero = 0.0
    eps = 2.220446049250313e-16
    sin = staticmethod(math.sin)
    cos = staticmethod(math.cos)
    sqrt = staticmethod(math.sqrt)
    asin = staticmethod(math.asin)
    acos = staticmethod(math.acos)
    atan2 = staticmethod(math.atan2)

    @staticmethod
    def mpf(v):
        return float(v)


_SIDES = "0 < a, b, c, d with a + b = c + d and (a + b) sqrt(K) < pi"
_KRANGE = "K >= 0 (one common curvature) with (a + b) sqrt(K) < pi"
#: cap of the extra digits for nearly flat sheets (K L^2 below 1e-2000 adds no more)
_MAX_EXTRA = 2000


def _unpack(slits, K):
    """Four (a, b, c, d, K) tuples of exact numbers (Fraction or SymPy) from Slit-like
    objects, 5-tuples or 4-tuples + K; ValueError naming the bad entry otherwise."""
    what = "a sequence of four slits (Slit objects or (a, b, c, d[, K]) tuples)"
    if slits is None or isinstance(slits, (str, bytes)) or not hasattr(slits, "__iter__"):
        raise ValueError(f"slits must be {what}, got {slits!r}")
    try:
        items = list(slits)
    except TypeError:
        raise ValueError(f"slits must be {what}") from None
    if len(items) != 4:
        raise ValueError(f"a 3x3 tessellation has four slits; got {len(items)}")
    out = []
    for i, s in enumerate(items, start=1):
        if all(hasattr(s, n) for n in ("a", "b", "c", "d", "K")):
            vals = (s.a, s.b, s.c, s.d, s.K)
        else:
            try:
                if isinstance(s, (str, bytes)):
                    raise TypeError
                vals = tuple(s)
            except TypeError:
                raise ValueError(f"slit {i}: expected a Slit or a tuple (a, b, c, d[, K]), got {s!r}") from None
            if len(vals) == 4:
                if K is None:
                    raise ValueError(f"slit {i}: (a, b, c, d) given without K; pass K=...")
                vals = vals + (K,)
            elif len(vals) != 5:
                raise ValueError(f"slit {i}: expected (a, b, c, d) or (a, b, c, d, K), got {len(vals)} values")
        out.append(tuple(_exact(v, f"slit {i}: " + ("curvature K" if j == 4 else f"side {'abcd'[j]}"),
                                _KRANGE if j == 4 else _SIDES)
                         for j, v in enumerate(vals)))
    return out


def _exact(v, name, allowed):
    """The one input rule (numeric.input.numbers): an exact number, or ValueError."""
    return _exact_arg(v, name, allowed)[0]


def _conv(ctx, v):
    """An exact number (Fraction or SymPy, see :func:`_exact`) in ``ctx`` (or float64)."""
    if ctx is _Float:
        try:
            return float(v)
        except OverflowError:
            raise ValueError(f"{v} is beyond the float64 range; use dps=...") from None
    return eval_exact(ctx, v)


def _validate(ctx, slits):
    """Convert and check the sides: positive, a + b = c + d, one common K >= 0, minor arcs."""
    conv = [tuple(_conv(ctx, v) for v in s) for s in slits]
    K = conv[0][4]
    for i, (a, b, c, d, Ki) in enumerate(conv, start=1):
        if Ki != K:
            raise ValueError(f"all four slits must share one curvature K; slit {i} has K = {Ki}, slit 1 has {K}")
        if Ki < 0:
            raise ValueError(f"K must be >= 0, got {Ki}")
        if min(a, b, c, d) <= 0:
            raise ValueError(f"slit {i}: side lengths must be > 0, got {(a, b, c, d)}")
        # float inputs such as 0.3 + 0.5 vs 0.35 + 0.45 differ in the last bit: accept a
        # relative mismatch of 1e-12 (the geometry itself never uses a + b = c + d)
        tol = ctx.mpf(10) ** -12 * (a + b + c + d)
        if abs((a + b) - (c + d)) > tol:
            raise ValueError(f"slit {i}: need a + b = c + d (geodesic slit), got {a + b} != {c + d}")
        if Ki > 0 and (a + b) * ctx.sqrt(Ki) >= ctx.pi:
            raise ValueError(f"slit {i}: need (a + b) sqrt(K) < pi (minor-arc slit), got {(a + b) * ctx.sqrt(Ki)}")
    return conv, K


class _Geo:
    """Scaled spherical functions for one curvature (planar limits at K = 0)."""

    def __init__(self, ctx, K):
        self.ctx = ctx
        self.K = K
        self.r = ctx.sqrt(K) if K != 0 else ctx.zero

    def sK(self, l):
        if self.K == 0:
            return l
        return self.ctx.sin(l * self.r) / self.r

    def H(self, l):
        if self.K == 0:
            return l * l / 2
        s = self.ctx.sin(l * self.r / 2) / self.r   # no underflow for tiny K
        return 2 * s * s

    def Hinv(self, h):
        ctx = self.ctx
        if h <= 0:
            return ctx.zero
        if self.K == 0:
            return ctx.sqrt(2 * h)
        v = self.r * ctx.sqrt(h / 2)
        if v > 1:
            v = ctx.one  # round-off at the antipode; lengths are < pi/sqrt(K) here
        return 2 * ctx.asin(v) / self.r

    def side(self, p, q, theta):
        """Third side of a triangle with sides p, q and included angle theta (haversine law)."""
        s = self.ctx.sin(theta / 2)
        return self.Hinv(self.H(p - q) + self.sK(p) * self.sK(q) * 2 * s * s)

    def angle(self, p, q, o, scale):
        """Angle between sides p and q opposite side o (half-angle formula).

        Small negative excesses from rounding are set to zero; a real violation of the
        triangle inequality means the state is outside the feasible domain.
        """
        ctx = self.ctx
        s = (p + q + o) / 2
        parts = [s - p, s - q, s - o]
        tol = 256 * ctx.eps * scale
        for i, v in enumerate(parts):
            if v < 0:
                if v < -tol:
                    raise ValueError("state outside the feasible domain (an opening angle would exceed pi)")
                parts[i] = ctx.zero
        num = self.sK(parts[0]) * self.sK(parts[1])
        den = self.sK(s) * self.sK(parts[2])
        return 2 * ctx.atan2(ctx.sqrt(num), ctx.sqrt(den))


def _beta_of_alpha(geo, slit, alpha):
    """Opening angle beta of an intact slit at opening angle alpha (sum of two triangle angles)."""
    a, b, c, d, _ = slit
    e = geo.side(a, d, alpha)
    if e == 0:                       # X1 = X2 (kite at its compact state): beta = pi
        return geo.ctx.pi
    scale = a + b + c + d
    t1 = geo.angle(a, e, d, scale)   # angle F2 X1 X2
    t2 = geo.angle(b, e, c, scale)   # angle X2 X1 F1
    return t1 + t2


def _state_ctx(ctx, slits, xv):
    conv, K = _validate(ctx, slits)
    if not -1 <= xv <= 1:
        raise ValueError(f"x = cos(beta_1) must lie in [-1, 1], got {xv}")
    geo = _Geo(ctx, K)
    try:
        return _state_chain(ctx, geo, conv, K, xv)
    except ValueError:
        raise ValueError(f"x = cos(beta_1) = {xv} is outside the feasible domain [-1, c_r] "
                         "of the loop (an opening angle would exceed pi)") from None


def _state_chain(ctx, geo, conv, K, xv):
    beta1 = ctx.acos(xv)
    beta = beta1
    for slit in (conv[3], conv[2], conv[1]):       # g_4 acts first
        beta = _beta_of_alpha(geo, slit, ctx.pi - beta)
    alpha_hat = ctx.pi - beta                       # alpha_hat_1 = pi - beta_2
    a1, b1, c1, d1, _ = conv[0]
    q1 = geo.side(a1, d1, alpha_hat)                # eq:cosq1sk (haversine form)
    if q1 == 0:
        betaL = ctx.zero
    else:
        betaL = geo.angle(a1, q1, d1, a1 + b1 + c1 + d1)   # beta_1^L, eq:cosbeta1L
    betaR = beta1 - betaL
    c1hat = geo.side(q1, b1, betaR)                 # eq:cosc1hat
    return {"K": K, "beta1": beta1, "beta2": beta, "alpha_hat": alpha_hat, "q1": q1,
            "beta1L": betaL, "beta1R": betaR, "c1hat": c1hat, "c1": c1, "b1": b1,
            "elongation": c1hat - c1}


def _extra_digits(ctx, slits):
    """Digits lost in c_1 - c_hat_1 = O(K L^3) for nearly flat sheets."""
    K = ctx.mpf(slits[0][4])
    if K == 0:
        return 0
    L = max(ctx.mpf(v) for s in slits for v in s[:4])
    return min(_MAX_EXTRA, max(0, int(-ctx.log10(K * L * L))) + 5)


def _evaluate(slits, x, dps, K, keys, k_s=1):
    """The requested quantities; "energy" = (k_s/2) elongation^2 is formed in the working
    context, so no digits are lost to the caller's global precision."""
    dps = _dps(dps)
    slits = _unpack(slits, K)
    if dps is None:
        st = _state_ctx(_Float, slits, float(real_input_float(x, "x = cos(beta_1)", "[-1, 1]")))
        st["energy"] = _conv(_Float, k_s) * st["elongation"] ** 2 / 2
        out = tuple(st[k] for k in keys)
        if not all(math.isfinite(v) for v in out):
            raise ValueError("the result is beyond the float64 range (huge k_s or sides); "
                             "use dps=...")
        return out
    with working(dps) as ctx:
        ctx.prec += int(3.33 * _extra_digits(ctx, [[_conv(ctx, v) for v in s] for s in slits]))
        st = _state_ctx(ctx, slits, real_input_mp(ctx, x, "x = cos(beta_1)", "[-1, 1]"))
        st["energy"] = _conv(ctx, k_s) * st["elongation"] ** 2 / 2
        return tuple(result(st[k], dps) for k in keys)


def _map_x(func, x, dps):
    """Scalar in, scalar out; array-like in, numpy array out (object dtype for mpmath)."""
    if isinstance(x, (list, tuple, np.ndarray)):
        arr = np.asarray(x, dtype=object)
        vals = [func(v) for v in arr.ravel()]
        return np.array(vals, dtype=float if dps is None else object).reshape(arr.shape)
    return func(x)


def single_spring_energy(slits, x, dps=None, k_s=1, *, K=None):
    """Elastic energy ``E_S = (k_S/2)(c_1 - c_hat_1)^2`` of the single-spring model.

    ``slits``: four slits C_1..C_4 -- ``Slit`` objects (attributes ``a, b, c, d, K``),
    ``(a, b, c, d, K)`` tuples, or ``(a, b, c, d)`` tuples with ``K=...``; one common
    ``K >= 0``, ``a + b = c + d``, ``(a + b) sqrt(K) < pi``.  ``x = cos(beta_1)`` in the loop's
    feasible domain ``[-1, c_r]``.  ``dps``: None for float64, else mpmath digits.
    Raises ``ValueError`` outside the domain.

    >>> sl = [(0.3, 0.5, 0.3, 0.5)] * 4
    >>> single_spring_energy(sl, -1.0, K=1.0)       # undeployed: zero energy
    0.0
    >>> round(single_spring_energy(sl, 0.0, K=0.0), 12)   # planar parallelograms: floppy
    0.0
    """
    k_s = _exact(k_s, "spring stiffness k_s", "k_s > 0")
    if not k_s > 0:
        raise ValueError(f"spring stiffness k_s must be > 0, got {k_s}")
    return _map_x(lambda v: _evaluate(slits, v, dps, K, ("energy",), k_s)[0], x, dps)


def spring_elongation(slits, x, dps=None, *, K=None):
    """Signed elongation ``c_hat_1 - c_1`` (so ``Delta_S = |c_hat_1 - c_1|``), same arguments."""
    return _map_x(lambda v: _evaluate(slits, v, dps, K, ("elongation",))[0], x, dps)


def alpha1_hat(slits, x, dps=None, *, K=None):
    """The angle ``alpha_hat_1 = pi - beta_2`` reached at slit C_1 through C_4, C_3, C_2."""
    return _map_x(lambda v: _evaluate(slits, v, dps, K, ("alpha_hat",))[0], x, dps)


def spring_state(slits, x, dps=None, *, K=None):
    """All intermediate quantities (beta_1, beta_2, alpha_hat, q1, beta1L, beta1R, c1hat, c1,
    elongation = c1hat - c1, energy = elongation^2/2 for k_S = 1) as a dict."""
    keys = ("beta1", "beta2", "alpha_hat", "q1", "beta1L", "beta1R", "c1hat", "c1", "elongation",
            "energy")
    return dict(zip(keys, _evaluate(slits, x, dps, K, keys)))
