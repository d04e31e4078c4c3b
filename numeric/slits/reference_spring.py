r"""Independent reference: the single-spring 3x3 tessellation (SM Sec. VI.A) built from 3D vectors.

Nothing here uses the paper's closed forms (no gbar, g_i, eq:cosq1sk, eq:cosbeta1L,
eq:cosc1hat, eq:cosc1hatsk, nor the relation alpha_i = pi - beta_{i+1} of
eq:supp-cosalphai).  Rigid panels are *placed* on the sphere by rotations and every angle
and length of the deployed state is *measured* on the placed unit vectors.
:func:`alpha_hat_rules` evaluates the two candidate closed forms of eq:cosc1hatsk with
:class:`numeric.slits.slit.Slit` for comparison.

Pattern (undeployed, on the unit sphere; lengths are scaled, A = a sqrt(K), coordinates are
multiplied by 1/sqrt(K) on output).  Hinges H_1..H_4 are the corners of the central panel Z,
counter-clockwise seen from outside; slit C_i runs along the side H_{i-1} H_i of Z and has
F2_i = H_i, X1_i = H_{i-1} (so F2_i = X1_{i+1}: the end of C_i lies on C_{i+1}), with
|F2 X1| = a_i, |X1 F1| = b_i, |F1 X2| = c_i, |X2 F2| = d_i (SM Fig. S2 notation).

* Z: H_1 at the north pole, H_3 at arc e (the diagonal, ``shape`` in (0, 1) picks it inside
  its admissible interval) on meridian 0; H_2 at arcs (a_2, a_3) from (H_1, H_3) to the right
  of H_1 -> H_3, H_4 at arcs (a_1, a_4) to the left (each by the Gram system of the two
  centres and their cross product).  Z must come out convex (its measured corner angles
  theta_i in (0, pi)), else ``ValueError``.
* Panel P_i (hinged to Z at H_i) carries X2_i at arc d_i from H_i towards H_{i-1} and F1_{i+1}
  at arc b_{i+1} from H_i on the prolongation of the side H_{i+1} H_i beyond H_i: every slit is
  one straight cut F2_i .. F1_i of length a_i + b_i = c_i + d_i at rest.
* Panel Q_i (a corner panel) is a rigid bar of length c_i hinged to P_{i-1} at F1_i and to
  P_i at X2_i; its other points play no part.  The hinge of Q_1 at X2_1 (above C_1) is cut.

Deployment and propagation (rigid-body placement only; rotation about the axis O H_i by the
Rodrigues formula; signed angles at P from Q to R are measured as
``atan2(det[P, Q, R], Q.R - (P.Q)(P.R))``, counter-clockwise positive):

1. Z is fixed.  P_4 is turned about H_4 by phi_4 = pi - beta_1, beta_1 = arccos(x): a rotation
   about O H_4 turns the tangent plane at H_4 rigidly, so the measured opening angle of C_1 at
   X1_1 = H_4 (from F1_1 to H_1) is beta_1 (returned as ``beta1_measured``).
2. For i = 4, 3, 2: X2_i is known (on the placed P_i); P_{i-1} is turned about H_{i-1} by the
   angle phi that makes the measured arc |F1_i X2_i| equal to c_i (the bar Q_i closes slit
   C_i).  X2_i . R(H_{i-1}, phi) F1_i^0 = p cos(phi) + q sin(phi) + r with p, q, r dot and
   triple products of the vectors; of the two solutions the one whose void F2 X1 F1 X2 is
   convex (all four measured signed angles in [0, pi]) is taken -- at the undeployed state
   they coincide, and that root continues it.  The four angles of each void are returned.
3. After C_2, P_1 is placed: X2_1 (the copy of the cut hinge on P_1, reached through C_4, C_3,
   C_2) and F1_1 (the hinge of Q_1 on P_4, placed in step 1) are known.  Measured:
   ``alpha_hat`` = signed angle at H_1 from H_4 to X2_1 (the angle of the chain-placed panel
   P_1 at F2 of C_1), ``beta2_measured`` = opening of C_2 at H_1 (from F1_2 to H_2) and
   ``c_hat`` = geodesic |F1_1 X2_1| (``c_hat_chord`` the straight chord; both in units of the
   sphere of radius 1/sqrt(K)).  The free bar Q_1 turns about F1_1 onto the great circle
   through X2_1 (shortest spring): its copy of the cut hinge is ``Y`` at arc c_1 from F1_1,
   and ``spring_length`` = geodesic |Y X2_1| = |c_hat - c_1| (SM: Delta_S).

Checked equations: eq:cosc1hatsk (the angle alpha_hat_1: the measurement agrees with
cos(alpha_hat_1) = -g_2 o g_3 o g_4(cos beta_1), not with the printed alpha_hat_1 =
arccos[g_2 o g_3 o g_4(cos beta_1)]; and the value c_hat_1), through it eq:cosq1sk,
eq:cosbeta1L, eq:cosc1hat, and the chain eq:supp-cosbetai / eq:supp-cosalphai /
eq:supp-sp-gi.  ``c_hat`` is the geodesic length, the quantity ``c1hat`` of
:func:`numeric.slits.spring.spring_state`.

Domain: K > 0 (the sphere; the plane K = 0 is not built here) with (shortest side)^2 K >=
1e-800, four slits with sides > 0, a_i + b_i = c_i + d_i, (a_i + b_i) sqrt(K) < pi (validated
by :class:`numeric.slits.slit.Slit`, which is used for nothing else in the construction), a
convex Z for the chosen ``shape``, and x = cos(beta_1) in [-1, top], where top is where a void
of C_4, C_3 or C_2 stops closing convexly (an opening angle reaches pi; for the loops tried it
is the c_r of :meth:`numeric.slits.loop.Loop.domain`).  Outside it ``ValueError``.  The
measured c_hat does not depend on the shape of Z (a test checks this).

Precision: all work in a private mpmath context (:func:`numeric.input.precision.working`) at
``dps`` + 15 guard digits (more for short scaled sides); the global precision is never
assigned.  Measured at dps = 40 against the closed forms at 70 digits: |alpha_hat error|
<= 1e-40 and relative c_hat error <= 5e-41 on seeded random loops.  The closures have a
double root at the undeployed state, so alpha_hat keeps about half of its digits for
1 + x below 10^-(dps/2) (1e-29 absolute at x = -1 itself); c_hat keeps all of them
(c_hat = c_1 at x = -1).  About 10 ms per point at 40 digits.
"""
from __future__ import annotations

from fractions import Fraction

import mpmath

from numeric.input.numbers import eval_exact, real_input_mp
from numeric.input.precision import check_dps, result, to_ctx, working
from numeric.slits.loop import Loop
from numeric.slits.slit import Slit
from numeric.slits.spring import spring_state

__all__ = ["single_spring_3d", "alpha_hat_rules", "separation_evidence"]

#: shortest side * sqrt(K) accepted is 10**-_MIN_SCALED_EXP (bounds the extra working digits)
_MIN_SCALED_EXP = 400
_X_RANGE = "x = cos(beta_1) in [-1, 1] (the spring model's feasible part of it)"


# ----------------------------------------------------------------------------- vectors
def _dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def _cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def _lin(*terms):
    """sum of coefficient * vector."""
    return tuple(sum(c * v[k] for c, v in terms) for k in range(3))


def _arc(ctx, p, q):
    """Geodesic angle between unit vectors (atan2 form: accurate near 0 and pi)."""
    n = _cross(p, q)
    return ctx.atan2(ctx.sqrt(_dot(n, n)), _dot(p, q))


def _chord(ctx, p, q):
    d = (p[0] - q[0], p[1] - q[1], p[2] - q[2])
    return ctx.sqrt(_dot(d, d))


def _signed(ctx, P, Q, R):
    """Counter-clockwise angle at P (seen from outside) from the arc PQ to the arc PR."""
    return ctx.atan2(_dot(P, _cross(Q, R)), _dot(Q, R) - _dot(P, Q) * _dot(P, R))


def _tangent(ctx, P, Q):
    """Unit tangent at P of the great circle towards Q."""
    t = _lin((1, Q), (-_dot(P, Q), P))
    n = ctx.sqrt(_dot(t, t))
    if n == 0:
        raise ValueError("degenerate pattern: two hinges coincide or are antipodal")
    return tuple(v / n for v in t)


def _along(ctx, P, Q, s):
    """The point at arc s from P on the great circle towards Q (s < 0: away from Q)."""
    t = _tangent(ctx, P, Q)
    return _lin((ctx.cos(s), P), (ctx.sin(s), t))


def _rotate(ctx, n, phi, v):
    """Rotation of v by phi about the unit axis n (right hand: counter-clockwise from outside)."""
    c, s = ctx.cos(phi), ctx.sin(phi)
    return _lin((c, v), (s, _cross(n, v)), ((1 - c) * _dot(n, v), n))


def _third(ctx, P, Q, r, s, left):
    """The unit vector at arcs r from P and s from Q, left (det[P, Q, Y] > 0) or right of P -> Q."""
    cosE = _dot(P, Q)
    n = _cross(P, Q)
    sin2 = _dot(n, n)
    if sin2 == 0:
        raise ValueError("degenerate pattern: diagonal of the central panel of zero length")
    cr, cs = ctx.cos(r), ctx.cos(s)
    u = (cr - cs * cosE) / sin2
    v = (cs - cr * cosE) / sin2
    w2 = (1 - (u * u + v * v + 2 * u * v * cosE)) / sin2
    if w2 <= 0:
        raise ValueError("no central panel with these sides and this shape (triangle inequality)")
    w = ctx.sqrt(w2)
    return _lin((u, P), (v, Q), (w if left else -w, n))


# ----------------------------------------------------------------------------- input
def _slits_exact(slits, K):
    what = "a sequence of four slits (Slit objects, (a, b, c, d) or (a, b, c, d, K) tuples)"
    if slits is None or isinstance(slits, (str, bytes)) or not hasattr(slits, "__iter__"):
        raise ValueError(f"slits must be {what}, got {slits!r}")
    items = list(slits)
    if len(items) != 4:
        raise ValueError(f"slits: a 3x3 tessellation has four slits C_1..C_4, got {len(items)}")
    out = []
    for i, s in enumerate(items, start=1):
        if isinstance(s, Slit):
            sl = s
        else:
            if isinstance(s, (str, bytes)) or not hasattr(s, "__iter__"):
                raise ValueError(f"slit {i}: expected a Slit or a tuple (a, b, c, d[, K]), got {s!r}")
            vals = tuple(s)
            if len(vals) == 4:
                if K is None:
                    raise ValueError(f"slit {i}: (a, b, c, d) given without K; pass K=...")
                vals = vals + (K,)
            elif len(vals) != 5:
                raise ValueError(f"slit {i}: expected (a, b, c, d) or (a, b, c, d, K), "
                                 f"got {len(vals)} values")
            try:
                sl = Slit(*vals)
            except ValueError as err:
                raise ValueError(f"slit {i}: {err}") from None
        out.append(sl)
    with working(30) as ctx:
        Ks = [eval_exact(ctx, s.K) for s in out]
        if K is not None:
            Kv = real_input_mp(ctx, K, "curvature K", "K > 0")
            if any(abs(k - Kv) > abs(Kv) * ctx.mpf(10) ** -25 for k in Ks):
                raise ValueError(f"curvature K = {K} differs from the K of the slits")
        if any(k != Ks[0] for k in Ks):
            raise ValueError("all four slits must share one curvature K")
        if not Ks[0] > 0:
            raise ValueError("curvature K must be > 0 (the sphere; K = 0 is not built here), "
                             f"got {mpmath.nstr(Ks[0], 10)}")
    return out


def _shape_ctx(ctx, shape):
    v = real_input_mp(ctx, shape, "shape", "0 < shape < 1")
    if not 0 < v < 1:
        raise ValueError(f"shape must lie in (0, 1) (position of the diagonal of Z in its "
                         f"admissible interval), got {shape}")
    return v


def _extra_digits(ctx, lengths):
    """Digits lost to cos(l) ~ 1 for short scaled lengths l (l = side * sqrt(K))."""
    small = min(lengths)
    if small < ctx.mpf(10) ** -_MIN_SCALED_EXP:
        raise ValueError(f"curvature K too small for this reference: need (shortest side)^2 K "
                         f">= 1e-{2 * _MIN_SCALED_EXP}, got {mpmath.nstr(small * small, 5)}")
    return max(0, int(-2 * ctx.log10(small)) + 3) if small < 1 else 0


# ----------------------------------------------------------------------------- construction
def _pattern(ctx, A, B, D, shape):
    """Undeployed hinges H[1..4] and panel points X2^0[i], F1^0[i] (index 1..4; [0] unused)."""
    lo = max(abs(A[2] - A[3]), abs(A[1] - A[4]))
    hi = min(A[2] + A[3], A[1] + A[4], ctx.pi)
    if not lo < hi:
        raise ValueError("the sides a_1..a_4 admit no central panel (quadrilateral inequality)")
    e = lo + shape * (hi - lo)
    H = [None] * 5
    H[1] = (ctx.zero, ctx.zero, ctx.one)
    H[3] = (ctx.sin(e), ctx.zero, ctx.cos(e))
    H[2] = _third(ctx, H[1], H[3], A[2], A[3], left=False)
    H[4] = _third(ctx, H[1], H[3], A[1], A[4], left=True)
    nxt = lambda i: i % 4 + 1          # noqa: E731
    prv = lambda i: (i - 2) % 4 + 1    # noqa: E731
    theta = [None] + [_signed(ctx, H[i], H[nxt(i)], H[prv(i)]) for i in range(1, 5)]
    if not all(0 < t < ctx.pi for t in theta[1:]):
        raise ValueError("the central panel is not convex for this shape; choose another shape "
                         "in (0, 1)")
    X2 = [None] * 5
    F1 = [None] * 5
    for i in range(1, 5):
        X2[i] = _along(ctx, H[i], H[prv(i)], D[i])          # on P_i, along the side a_i
        j = nxt(i)
        F1[j] = _along(ctx, H[i], H[j], -B[j])              # on P_i, prolongation of a_{j}
    return H, X2, F1, theta, e


def _void_angles(ctx, F2, X1, F1, X2, tol):
    """(alpha, beta, gamma, delta) of the void F2 X1 F1 X2 (counter-clockwise), each mapped to
    (-pi, pi] with values within tol of -pi read as pi."""
    out = []
    for P, Q, R in ((F2, X1, X2), (X1, F1, F2), (F1, X2, X1), (X2, F2, F1)):
        t = _signed(ctx, P, Q, R)
        if t < -ctx.pi + tol:
            t += 2 * ctx.pi
        out.append(t)
    return out


def _close(ctx, Hc, F1_0, X2, C, F2, tol):
    """Turn the panel hinged at Hc (carrying F1_0) so that arc |F1 X2| = C and the void
    F2 Hc F1 X2 is convex.  Returns (phi, F1, angles)."""
    nF = _dot(Hc, F1_0)
    nX = _dot(Hc, X2)
    p = _dot(X2, F1_0) - nF * nX
    q = _dot(X2, _cross(Hc, F1_0))
    rhs = ctx.cos(C) - nF * nX
    R = ctx.sqrt(p * p + q * q)
    if R == 0:
        raise ValueError("degenerate closure (a hinge of the bar lies on the turning axis)")
    ratio = rhs / R
    if abs(ratio) > 1:
        if abs(ratio) - 1 > tol:
            raise ValueError("the bar cannot close the slit: outside the feasible domain")
        ratio = ctx.one if ratio > 0 else -ctx.one
    base = ctx.atan2(q, p)
    spread = ctx.acos(ratio)
    found = []
    for phi in (base + spread, base - spread):
        F1 = _rotate(ctx, Hc, phi, F1_0)
        ang = _void_angles(ctx, F2, Hc, F1, X2, tol)
        if all(-tol <= t <= ctx.pi + tol for t in ang):
            phi = ctx.atan2(ctx.sin(phi), ctx.cos(phi))
            found.append((phi, F1, ang))
    if not found:
        raise ValueError("no convex void closes this slit: x is outside the feasible domain")
    return found[0]


def _build(ctx, conv, x, shape, tol):
    r = ctx.sqrt(conv[0][4])
    A = [None] + [s[0] * r for s in conv]
    B = [None] + [s[1] * r for s in conv]
    C = [None] + [s[2] * r for s in conv]
    D = [None] + [s[3] * r for s in conv]
    H, X2_0, F1_0, theta, e = _pattern(ctx, A, B, D, shape)
    beta1 = ctx.acos(x)
    phi = [None] * 5
    phi[4] = ctx.pi - beta1                                 # step 1
    F1_1 = _rotate(ctx, H[4], phi[4], F1_0[1])
    voids = {}
    for i in (4, 3, 2):                                     # step 2: C_4, C_3, C_2
        X2 = _rotate(ctx, H[i], phi[i], X2_0[i])
        phi[i - 1], F1, ang = _close(ctx, H[i - 1], F1_0[i], X2, C[i], H[i], tol)
        voids[i] = {"alpha": ang[0], "beta": ang[1], "gamma": ang[2], "delta": ang[3],
                    "closure_residual": _arc(ctx, F1, X2) - C[i],
                    "F1": F1, "X2": X2}
    X2_1 = _rotate(ctx, H[1], phi[1], X2_0[1])              # step 3
    alpha_hat = _signed(ctx, H[1], H[4], X2_1)
    if alpha_hat < -ctx.pi + tol:
        alpha_hat += 2 * ctx.pi
    beta2 = _signed(ctx, H[1], voids[2]["F1"], H[2])
    if beta2 < -ctx.pi + tol:
        beta2 += 2 * ctx.pi
    beta1_m = _signed(ctx, H[4], F1_1, H[1])
    if beta1_m < -ctx.pi + tol:
        beta1_m += 2 * ctx.pi
    chat = _arc(ctx, F1_1, X2_1)
    # the free bar Q_1 (hinged at F1_1) on the great circle through X2_1: its copy of the hinge
    Y = _along(ctx, F1_1, X2_1, C[1]) if chat > 0 else None
    spring = _arc(ctx, Y, X2_1) if Y is not None else C[1]
    return {"r": r, "H": H, "X2_1": X2_1, "F1_1": F1_1, "Y": Y, "theta": theta, "diagonal": e,
            "phi": phi, "voids": voids, "alpha_hat": alpha_hat, "beta2": beta2,
            "beta1": beta1, "beta1_m": beta1_m, "chat": chat,
            "chat_chord": _chord(ctx, F1_1, X2_1), "spring": spring}


def single_spring_3d(slits, K, x, dps=40, *, shape="1/2"):
    """The single-spring configuration at ``x = cos(beta_1)``, built and measured in 3D.

    ``slits``: C_1..C_4 as :class:`numeric.slits.slit.Slit` objects or (a, b, c, d) tuples
    (with ``K``) or (a, b, c, d, K) tuples; ``K > 0`` (``None``: take it from the slits);
    ``x`` in the feasible part of [-1, 1]; ``dps`` digits (an int); ``shape`` in (0, 1)
    chooses the central panel among the quadrilaterals with sides a_1..a_4 (the result does
    not depend on it).  See the module docstring for the construction.

    Returns a dict of global-context mpf values (rounded once to ``dps`` digits):
    ``c_hat`` (geodesic |F1_1 X2_1|, eq:cosc1hat), ``c_hat_chord``, ``alpha_hat`` (angle of
    the chain-placed panel P_1 at F2 of C_1), ``beta2_measured``, ``beta1_measured``,
    ``spring_length`` (= |c_hat - c_1|), ``elongation`` (c_hat - c_1), ``energy``
    ((c_hat - c_1)^2 / 2, k_S = 1), ``phi`` (turning angles of P_1..P_4 from the rest state),
    ``voids`` ({i: (alpha_i, beta_i, gamma_i, delta_i)} measured for i = 4, 3, 2),
    ``closure_residual`` (largest |arc F1_i X2_i - c_i|, scaled lengths), ``points`` (H_1..H_4,
    F1_1, X2_1, Y on the sphere of radius 1/sqrt(K)).  ``ValueError`` outside the domain.

    >>> out = single_spring_3d([(0.3, 0.5, 0.3, 0.5)] * 4, 1, -1, dps=20)   # undeployed
    >>> mpmath.nstr(out["c_hat"], 15), abs(out["alpha_hat"]) < 1e-8
    ('0.3', True)
    """
    dps = check_dps(dps)
    if dps is None:
        raise ValueError("dps must be an integer number of digits (this reference is mpmath only)")
    sl = _slits_exact(slits, K)
    with working(dps) as ctx:
        Kv = eval_exact(ctx, sl[0].K)
        lengths = [eval_exact(ctx, v) * ctx.sqrt(Kv) for s in sl for v in s.lengths]
        ctx.prec += int(3.33 * _extra_digits(ctx, lengths))
        conv = [tuple(eval_exact(ctx, v) for v in s.lengths + (s.K,)) for s in sl]
        xv = real_input_mp(ctx, x, "x = cos(beta_1)", _X_RANGE)
        if not -1 <= xv <= 1:
            raise ValueError(f"x = cos(beta_1) must lie in [-1, 1], got {x}")
        sh = _shape_ctx(ctx, shape)
        tol = ctx.mpf(2) ** (-(ctx.prec * 2) // 5)
        st = _build(ctx, conv, xv, sh, tol)
        Rad = 1 / st["r"]
        c1 = conv[0][2]
        chat = st["chat"] * Rad
        el = chat - c1
        pts = {f"H{i}": st["H"][i] for i in range(1, 5)}
        pts.update(F1_1=st["F1_1"], X2_1=st["X2_1"])
        if st["Y"] is not None:
            pts["Y"] = st["Y"]
        out = {
            "c_hat": chat,
            "c_hat_chord": st["chat_chord"] * Rad,
            "alpha_hat": st["alpha_hat"],
            "beta2_measured": st["beta2"],
            "beta1_measured": st["beta1_m"],
            "spring_length": st["spring"] * Rad,
            "elongation": el,
            "energy": el * el / 2,
            "phi": [st["phi"][i] for i in range(1, 5)],
            "closure_residual": max(abs(v["closure_residual"]) for v in st["voids"].values()),
            "central_angles": st["theta"][1:],
        }
        res = {k: result(v, dps) for k, v in out.items()}
        res["voids"] = {i: result([v["alpha"], v["beta"], v["gamma"], v["delta"]], dps)
                        for i, v in st["voids"].items()}
        res["points"] = {k: result([Rad * c for c in p], dps) for k, p in pts.items()}
        return res


def alpha_hat_rules(slits, K, x, dps=40):
    """The two candidate closed forms of alpha_hat_1 of eq:cosc1hatsk, from
    :class:`numeric.slits.slit.Slit` (g_i(y) = gbar_i(-y), eq:supp-sp-gi):

    ``corrected`` = arccos(-g_2 o g_3 o g_4(x)) and ``printed`` = arccos(g_2 o g_3 o g_4(x)),
    plus ``chain`` = g_2 o g_3 o g_4(x) = cos(beta_2).  ``ValueError`` outside the domain of
    the chain (see :meth:`numeric.slits.slit.Slit.gbar`).
    """
    dps = check_dps(dps)
    if dps is None:
        raise ValueError("dps must be an integer number of digits")
    sl = _slits_exact(slits, K)
    with working(dps) as ctx:
        xv = real_input_mp(ctx, x, "x = cos(beta_1)", _X_RANGE)
        if not -1 <= xv <= 1:
            raise ValueError(f"x = cos(beta_1) must lie in [-1, 1], got {x}")
        y = xv
        for s in (sl[3], sl[2], sl[1]):          # g_4 acts first; -y formed in ctx (no rounding)
            y = to_ctx(ctx, s.gbar(result(-y, dps + 20), dps=dps + 20))
        yv = max(-ctx.one, min(ctx.one, y))
        return {"chain": result(yv, dps), "corrected": result(ctx.acos(-yv), dps),
                "printed": result(ctx.acos(yv), dps)}


# ----------------------------------------------------------------------------- evidence
def _random_slit(rng, mobius):
    """Sides in (0.2, 0.7) as exact Fractions (a + b = c + d exactly)."""
    a = Fraction(rng.randint(250, 650), 1000)
    b = Fraction(rng.randint(250, 650), 1000)
    if mobius:
        return (a, b, a, b)
    lo, hi = max(Fraction(1, 5), a + b - Fraction(7, 10)), min(Fraction(7, 10), a + b - Fraction(1, 5))
    c = lo + (hi - lo) * Fraction(rng.randint(0, 1000), 1000)
    return (a, b, c, a + b - c)


def _sample(rng, k, dps):
    """One seeded test point: (slits, K, x, shape) inside the domain, or None."""
    K = (Fraction(1), Fraction(1, 10))[k % 2]
    mobius = k % 3 == 2
    slits = [_random_slit(rng, mobius) for _ in range(4)]
    try:
        cr = Loop(slits, K=K).domain(dps=20)[1]
    except ValueError:
        return None
    if cr < -0.9:
        return None
    for shape in (Fraction(1, 2), Fraction(1, 4), Fraction(3, 4)):
        for _ in range(8):
            x = Fraction(-19, 20) + (Fraction(int(cr * 10**6), 10**6) + Fraction(19, 20)) \
                * Fraction(rng.randint(0, 980), 1000)
            try:
                rules = alpha_hat_rules(slits, K, x, dps=dps)
            except ValueError:
                continue
            # the two rules coincide where cos(beta_2) = 0: keep away from it
            if abs(rules["chain"]) > 0.02:
                try:
                    single_spring_3d(slits, K, x, dps=10, shape=shape)
                except ValueError:
                    break
                return slits, K, x, shape, rules
    return None


def separation_evidence(dps=40, n=6, seed=0):
    """Seeded evidence for the sign of alpha_hat_1 in eq:cosc1hatsk.

    ``n`` random loops (exact sides in (0.2, 0.7); K alternately 1 and 1/10; every third loop
    Moebius, a_i = c_i and b_i = d_i), one x = cos(beta_1) each in [-0.95, c_r) away from
    cos(beta_2) = 0 (where the two rules coincide), plus the undeployed state x = -1 of every
    loop.  The 3D construction :func:`single_spring_3d` is compared with
    :func:`alpha_hat_rules` and with ``c1hat`` of :func:`numeric.slits.spring.spring_state`.

    Returns ``points`` (per loop: slits, K, x, measured alpha_hat and c_hat, both rules, the
    closed-form c_hat), ``max_err_corrected`` (largest |measured - corrected|),
    ``min_sep_printed`` (smallest |measured - printed|), ``max_rel_err_c_hat``,
    ``max_undeployed_err`` (largest |c_hat - c_1| at x = -1), ``digits`` (the fewest correct
    digits among those comparisons) and ``separates``: True iff the measurement agrees with the
    corrected rule and with the closed-form c_hat to dps - 5 digits, lies farther than 1e-3
    from the printed rule at every point, and gives c_hat = c_1 at x = -1.
    """
    import random

    dps = check_dps(dps)
    if dps is None or not 10 <= dps <= 2000:
        raise ValueError(f"dps must be an integer from 10 to 2000 digits, got {dps}")
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 1000:
        raise ValueError(f"n must be an integer from 1 to 1000, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    rng = random.Random(seed)
    points = []
    k = 0
    while len(points) < n and k < 50 * n:
        smp = _sample(rng, k, dps)
        k += 1
        if smp is None:
            continue
        slits, K, x, shape, rules = smp
        meas = single_spring_3d(slits, K, x, dps=dps, shape=shape)
        closed = spring_state([s + (K,) for s in slits], x, dps=dps)
        rest = single_spring_3d(slits, K, -1, dps=dps, shape=shape)
        points.append({"slits": slits, "K": K, "x": x, "alpha_hat": meas["alpha_hat"],
                       "corrected": rules["corrected"], "printed": rules["printed"],
                       "c_hat": meas["c_hat"], "c_hat_closed_form": closed["c1hat"],
                       "undeployed_c_hat_minus_c1": rest["elongation"]})
    if len(points) < n:
        raise ValueError(f"found only {len(points)} admissible loops for seed {seed}")
    with working(dps) as ctx:
        v = lambda p, key: to_ctx(ctx, p[key])   # noqa: E731
        err = max(abs(v(p, "alpha_hat") - v(p, "corrected")) for p in points)
        sep = min(abs(v(p, "alpha_hat") - v(p, "printed")) for p in points)
        cerr = max(abs(v(p, "c_hat") - v(p, "c_hat_closed_form")) / v(p, "c_hat_closed_form")
                   for p in points)
        uerr = max(abs(v(p, "undeployed_c_hat_minus_c1")) for p in points)
        worst = max(err, cerr, uerr)
        digits = dps if worst == 0 else int(-ctx.log10(worst))
        tol = ctx.mpf(10) ** (5 - dps)
        separates = bool(err < tol and cerr < tol and uerr < tol and sep > ctx.mpf("1e-3"))
        return {"points": points, "max_err_corrected": result(err, dps),
                "min_sep_printed": result(sep, dps), "max_rel_err_c_hat": result(cerr, dps),
                "max_undeployed_err": result(uerr, dps), "digits": min(digits, dps),
                "separates": separates}
