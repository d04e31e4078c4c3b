r"""Certified compatible states of a 3x3 loop: roots of g(x) = x on [-1, c_r] (eq:sp-comp).

:func:`certify_loop_states` (``Loop.compatible_states(certify=True)``) returns a list of
python-flint ``arb`` balls, each containing exactly one root, and proves that [-1, c_r]
holds no other root.  It works in t = 1 + x on [0, t_r] with

    g(x) - x = t h(t),   h(t) = rho(t) - 1,   rho(t) = prod_i 1/D_i(u_i)   (N0-scaled),

evaluated in ball arithmetic by the kernel (:mod:`numeric.slits.enclose`: coefficients
enclosed from the exact sides, t_r = c_r + 1 enclosed by an interval Newton test).

* x = -1 (t = 0, the undeployed state) is a root exactly: F(0) = prod w_i(0) = 0 evaluates
  to the exact ball 0 (w = u/D(u), D(0) > 0: the compact-state limit form, no 0/0).  It is
  returned as the exact point -1 (radius 0).  It is isolated when h(0) = g'(-1) - 1 != 0,
  which the ball of rho(0) = g'(-1) = prod 1/D_i(0) decides.
* x = c_r is a root exactly when t_r is an exact ball and h(t_r) is the exact ball 0 (Moebius
  loops, where c_r = 1 and every D_i(2) = 2 h1/N0 = 1 exactly: Corollary 1, eq:sp-para-loop).
* Other roots: interval Newton (Krawczyk form for one variable) on a box B,
  N(B) = m - h(m)/h'(B) with h'(B) = rho'(B) an enclosure excluding 0: N(B) inside B proves
  exactly one root in B, and the root lies in N(B) (iterated to ``digits``); N(B) disjoint
  from B proves B root-free.
* Exclusion: the rest of [0, t_r] is subdivided (bisection) until every box B has an
  enclosure of h over B (natural interval extension intersected with the centred form
  h(m) + h'(B)(B - m)) that excludes 0, or is disjoint from its Newton image, or (box ending
  at an exact root at t_r) has h'(B) of one sign (mean value theorem).
* Convexity lemma (``use_lemma=True``, default): g is strictly convex on [-1, c_r] unless the
  loop is floppy (SM Sec. III: w_i'' > 0 is a sum of positive terms, eq:supp-sp-ddg, and a
  composition of increasing convex maps with one strictly convex is strictly convex), so
  g(x) = x has at most two roots.  Once two roots are certified, the remaining part of the
  domain needs no exclusion; the certificate says so (``lemma``).  With
  ``use_lemma=False`` every remaining box is excluded by interval arithmetic (an
  independent check of the lemma's conclusion).  For K < 0 the lemma is false (lemma
  ``hyperbolic``, step ``hyperbolic.not_convex``) and is never used: every box is excluded,
  so any number of roots is certified.

The result is a :class:`CertifiedStates` (a list of balls in x) with ``.certificate``: a dict
with ``method``, ``precision_bits``, ``c_r`` (ball), ``roots`` (per root: ``x``, ``how``,
``box`` = uniqueness box in x), ``boxes`` (the excluded boxes in x with the test that
excluded each), ``lemma`` (None or what it was used for).  The working precision starts at
``digits * 3.33 + 20`` bits and is doubled when a test is undecided.
"""
from __future__ import annotations

from flint import arb

from numeric.slits import kernel as _k
from numeric.slits.backend_arb import UndecidableBranch, arb_backend, arb_precision
from numeric.slits.enclose import MAX_DOUBLINGS, _digits, loop_arb_data, start_bits

__all__ = ["CertifiedStates", "certify_loop_states", "MAX_BOXES"]

#: exclusion gives up (ValueError) after this many boxes
MAX_BOXES = 20000

_LEMMA = ("strict convexity of g on [-1, c_r] (SM Sec. III; eq:supp-sp-ddg): at most two "
          "roots of g(x) = x; two are certified, so the rest of the domain is root-free "
          "without exclusion")


class CertifiedStates(list):
    """Certified compatible states (``arb`` balls in x, ascending) with ``.certificate``."""

    def __init__(self, balls, certificate):
        super().__init__(balls)
        self.certificate = certificate

    def __repr__(self):
        return "CertifiedStates([" + ", ".join(b.str(20, radius=True) for b in self) + "])"


class _Undecided(UndecidableBranch):
    pass


def certify_loop_states(loop, digits=30, use_lemma=True, max_boxes=MAX_BOXES):
    """Certified roots of g(x) = x on [-1, c_r] of ``loop`` (see the module doc); each ball
    has radius <= 10^-digits (1 + |x|).  ``ValueError`` when the test stays undecided (e.g. a
    double root, a root at an inexact c_r) or more than ``max_boxes`` boxes are needed."""
    digits = _digits(digits)
    if not isinstance(use_lemma, bool):
        raise ValueError(f"use_lemma must be True or False, got {use_lemma!r}")
    if isinstance(max_boxes, bool) or not isinstance(max_boxes, int) or max_boxes < 1:
        raise ValueError(f"max_boxes must be a positive integer, got {max_boxes!r}")
    if loop.is_floppy:  # (Loop.compatible_states raises its FloppyLoopError first)
        raise ValueError("planar loop of parallelograms: g(x) = x for every x "
                              "(rigidly deployable, every state compatible)")
    if float(loop.K) < 0:        # the lemma is false on the hyperboloid (hyperbolic.not_convex)
        use_lemma = False
    prec = start_bits(digits)
    reason = ""
    for _ in range(MAX_DOUBLINGS + 1):
        try:
            with arb_precision(prec):
                return _certify(loop, digits, prec, use_lemma, max_boxes)
        except UndecidableBranch as err:
            reason = str(err)
        last = prec
        prec *= 2
    raise ValueError(f"compatible states of {loop!r}: not certified up to {last} bits of "
                     f"working precision ({reason})")


class _H:
    """h(t) = rho(t) - 1 and h'(t) = rho'(t) of the loop in ball arithmetic."""

    def __init__(self, bk, cfs):
        self.bk, self.cfs = bk, cfs

    def val(self, t):
        return _k.chain_rho(self.bk, self.cfs, t) - 1

    def der(self, t):
        return _k.chain_rho(self.bk, self.cfs, t, True)[1]

    def enclosure(self, B):
        """h over the box B: natural extension intersected with the centred form."""
        nat = None
        try:
            nat = self.val(B)
        except UndecidableBranch:
            pass
        try:
            d = self.der(B)
        except UndecidableBranch:
            d = None
        if d is not None and d.is_finite():
            m = arb(B.mid())
            cen = self.val(m) + d * (B - m)
            if nat is None or not nat.is_finite():
                return cen, d
            return nat.intersection(cen), d
        return nat, d


def _newton(H, B, d=None):
    """Interval Newton image N(B) = m - h(m)/h'(B), or None if h'(B) may vanish."""
    if d is None:
        try:
            d = H.der(B)
        except UndecidableBranch:
            return None
    if not d.is_finite() or d.contains(0):
        return None
    m = arb(B.mid())
    return m - H.val(m) / d


def _refine(H, B, N, digits):
    """Shrink the ball of the unique root in B (N = N(B) inside B) to radius 10^-digits |t|."""
    Y = N
    for _ in range(60):
        if Y.rel_accuracy_bits() >= digits * 3.3219280948873626 + 2:
            return Y
        Nn = _newton(H, Y)
        if Nn is None:
            break
        Yn = Nn.intersection(Y) if Nn.overlaps(Y) else None
        if Yn is None:
            raise _Undecided("interval Newton lost the root while refining")
        if Yn.rad() >= Y.rad():
            break
        Y = Yn
    if Y.rel_accuracy_bits() >= digits * 3.3219280948873626:
        return Y
    raise _Undecided(f"root ball {Y.str(10, radius=True)} not refined to {digits} digits")


def _certify(loop, digits, prec, use_lemma, max_boxes):
    bk = arb_backend(prec)
    cfs, tr, cr = loop_arb_data(loop, bk)
    H = _H(bk, cfs)
    zero = bk.zero
    roots = []  # (t ball, uniqueness box in t (lo, hi) or None, how)
    # x = -1: exact root
    F0 = _k.chain_value(bk, cfs, zero)
    if not F0.is_zero():  # pragma: no cover - w(0) = 0/D(0) is exact
        raise _Undecided("g(-1) = -1 did not evaluate exactly")
    h0 = H.val(zero)
    if h0.contains(0):
        raise _Undecided(f"g'(-1) = {(h0 + 1).str(10, radius=True)} cannot be separated "
                         "from 1 (double root at x = -1?)")
    roots.append((zero, None, "exact: g(-1) = -1 (w_i(0) = 0); isolated since "
                  f"g'(-1) = rho(0) = {(h0 + 1).str(12)} != 1 (limit form prod 1/D_i(0))"))
    end_root = False
    if tr.is_exact():
        htr = H.val(tr)
        if htr.is_zero():
            end_root = True
            roots.append((tr, None, "exact: h(t_r) = rho(t_r) - 1 = 0 exactly at the exact end "
                          "c_r (Moebius: D_i(2) = 2 h1/N0 = 1, Corollary 1)"))
    # candidate from the float path
    try:
        fl, _amb = loop._float_states()
    except (ValueError, ZeroDivisionError, OverflowError):
        fl = [-1.0]
    for xf in fl[1:]:
        if len(roots) >= 2 and use_lemma:
            break
        t0 = arb(1.0 + xf)
        if end_root and abs(t0 - tr) < 1e-6:
            continue
        hit = _krawczyk_at(H, t0, tr, digits)
        if hit is not None:
            roots.append(hit)
    boxes = []
    lemma = None
    if use_lemma and len(roots) >= 2:
        lemma = _LEMMA
    else:
        _exclude(H, bk, tr, roots, boxes, end_root, digits, use_lemma, max_boxes)
        if use_lemma and len(roots) >= 2:
            lemma = _LEMMA + " (used after the exclusion found the second root)"
    roots.sort(key=lambda r: float(r[0].mid()))
    balls = [r[0] - 1 for r in roots]
    cert = {
        "method": "interval Newton (Krawczyk) + interval exclusion in Arb ball arithmetic",
        "precision_bits": prec, "digits": digits, "c_r": cr,
        "roots": [{"x": r[0] - 1, "how": r[2],
                   "box": None if r[1] is None else (r[1][0] - 1, r[1][1] - 1)} for r in roots],
        "boxes": boxes, "lemma": lemma,
    }
    return CertifiedStates(balls, cert)


def _krawczyk_at(H, t0, tr, digits):
    """Certified root near the float guess t0 (uniqueness box of decreasing width)."""
    t = t0
    for _ in range(8):  # Newton on midpoints to the working precision
        try:
            d = H.der(t)
            if not d.is_finite() or d.contains(0):
                return None
            t = arb((t - H.val(t) / d).mid())
        except UndecidableBranch:
            return None
    for r in (1e-2, 1e-4, 1e-7, 1e-10, 1e-13):
        lo, hi = t - r * abs(t), t + r * abs(t)
        if not (lo > 0 and hi < tr):
            continue
        B = arb(lo.mid()).union(arb(hi.mid()))
        N = _newton(H, B)
        if N is not None and B.contains(N):
            Y = _refine(H, B, N, digits)
            return (Y, (arb(lo.mid()), arb(hi.mid())),
                    f"interval Newton: N(B) inside B for the box B of half-width {r:g} |t|")
    return None


def _exclude(H, bk, tr, roots, boxes, end_root, digits, use_lemma, max_boxes):
    """Exclude [0, t_r] minus the uniqueness boxes of ``roots`` by bisection (roots found on
    the way are certified and appended)."""
    top = arb(tr.upper())
    cuts = sorted((r[1] for r in roots if r[1] is not None), key=lambda b: float(b[0]))
    gaps, lo = [], arb(0)
    for a, b in cuts:
        gaps.append((lo, a))
        lo = b
    gaps.append((lo, tr if end_root else top))
    stack = list(reversed(gaps))
    count = 0
    while stack:
        if use_lemma and len(roots) >= 2:
            for a, b in reversed(stack):
                boxes.append({"x": _x_box(a, b), "by": "convexity lemma (at most two roots)"})
            return
        a, b = stack.pop()
        count += 1
        if count > max_boxes:
            raise ValueError(f"exclusion needs more than max_boxes = {max_boxes} boxes")
        B = a.union(b)
        enc, d = H.enclosure(B)
        if enc is not None and enc.is_finite() and not enc.contains(0):
            boxes.append({"x": _x_box(a, b), "by": "interval enclosure of h excludes 0"})
            continue
        if end_root and b is tr and d is not None and d.is_finite() and not d.contains(0):
            boxes.append({"x": _x_box(a, b), "by": "mean value: h' != 0 and h(t_r) = 0"})
            continue
        N = _newton(H, B, d)
        if N is not None:
            if not N.overlaps(B):
                boxes.append({"x": _x_box(a, b), "by": "interval Newton image disjoint"})
                continue
            if B.contains(N) and not (end_root and b is tr):
                Y = _refine(H, B, N, digits)
                if not (Y > 0 and Y < tr):  # the clamped extension beyond t_r has no say
                    raise _Undecided(f"a root at t = {Y.str(12, radius=True)} cannot be "
                                     "separated from the domain end c_r")
                roots.append((Y, (a, b), "interval Newton: N(B) inside B (found by the "
                              "exclusion)"))
                continue
        if (b - a) < bk.eps * 64:
            raise _Undecided(f"box [{a.str(12)}, {b.str(12)}] of t = 1 + x neither excluded "
                             "nor certified")
        m = arb(((a + b) / 2).mid())
        stack.append((m, b))
        stack.append((a, m))


def _x_box(a, b):
    return (a - 1, b - 1)
