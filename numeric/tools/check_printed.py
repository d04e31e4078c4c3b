"""``sqk check`` rows of the paper's *printed* formulas in the angles, on measured voids.

The transcription ``sqk_symbolic.slit.PRINTED`` of SM Sec. II (eq:supp-sp-dAlpha-dGamma,
eq:supp-sp-dBeta-dDelta, eq:supp-sp-dBeta-dAlpha, eq:supp-sp-dg, eq:sp-dfi, eq:kgbar with
eq:supp-sp-ddg, eq:supp-sp-id with eq:supp-tanSalpha2, eq:supp-sp-id-2 with
eq:supp-sp-dS_alpha/-gamma) is evaluated at the angles *measured* on the 3D-vector reference
void (:mod:`numeric.slits.reference`) and compared with ``mpmath.diff`` of the measured
angles (and with the numeric layer where it computes the same quantity).  At K = 0 the
formulas in scaled lengths are 0/0 and the sample is counted as a skip.
"""
from __future__ import annotations

import functools
import importlib

import mpmath

from numeric.input.precision import result, to_ctx, working
from numeric.slits import reference as _ref
from numeric.tools.check_expr import compile_expr
from numeric.tools.check_refs import num_slit, ref_digits, ref_slit
from numeric.tools.check_table import Row, attempt, available, compare

__all__ = ["printed_rows", "PRINTED_ROWS"]

#: (label, description) of the printed-formula rows, in the printed order.
PRINTED_ROWS = (
    ("eq:supp-sp-dAlpha-dGamma", "d gamma/d alpha (printed, measured void)"),
    ("eq:supp-sp-dBeta-dDelta", "d delta/d beta (printed, measured void)"),
    ("eq:supp-sp-dBeta-dAlpha", "d beta/d alpha (printed, measured void)"),
    ("eq:supp-sp-dg (angles)", "gbar' in the angles (printed, measured void)"),
    ("eq:sp-dfi", "g_i' = +sin d sin beta sin delta/(...) (printed)"),
    ("eq:kgbar*eq:supp-sp-ddg", "gbar'' = kbar_g [bracket] (printed, measured void)"),
    ("eq:supp-sp-id", "alpha+beta+gamma+delta = 2pi + K S_alpha + K S_gamma (tanSalpha2)"),
    ("eq:supp-sp-id-2", "the ratio of eq:supp-sp-id-2 equals 1 (A(alpha,K), B(gamma,K))"),
)


@functools.lru_cache(maxsize=None)
def _printed(label, swap=False):
    """Compiled ``PRINTED[label]`` as f(ctx, A, B, C, D, alpha, beta, gamma, delta).
    ``swap``: the same formula for the other triangle (A, D, alpha) -> (B, C, gamma)."""
    mod = importlib.import_module("sqk_symbolic.slit")
    S = mod.SYMBOLS
    expr = mod.PRINTED[label]
    if swap:
        expr = expr.xreplace({S["A"]: S["B"], S["D"]: S["C"], S["alpha"]: S["gamma"]})
    args = tuple(S[k] for k in ("A", "B", "C", "D", "alpha", "beta", "gamma", "delta"))
    return compile_expr(expr, args)


class _Measured:
    """Measured angles of the reference void at cos(alpha) = x and their alpha-derivatives
    (mpmath.diff of the measured angles), all at ``dps + 10`` digits."""

    def __init__(self, slit, x, dps):
        self.slit, self.x, self.dps = slit, x, dps
        with working(dps + 10) as ctx:
            self.alpha = result(ctx.acos(to_ctx(ctx, x)), dps + 40)
        self.angles = self._angles_at(self.alpha, dps + 25)
        self._d = {}

    def _angles_at(self, alpha, dps):
        with working(dps) as ctx:
            d = ref_digits(ctx, self.slit, ctx.cos(to_ctx(ctx, alpha)))
        return _ref.reference_angles(*self.slit[:5], alpha, d)

    def d_dalpha(self, k):
        """d(angle k)/d alpha (k = 1 beta, 2 gamma, 3 delta)."""
        if k not in self._d:
            with working(self.dps + 10) as ctx:
                f = lambda t: to_ctx(ctx, self._angles_at(t, int(ctx.prec / 3.33) + 5)[k])
                self._d[k] = result(ctx.diff(f, to_ctx(ctx, self.alpha)), self.dps + 10)
        return self._d[k]

    def printed(self, label, swap=False):
        # generous digits: the bracket of eq:supp-sp-ddg cancels near parallelograms
        with working(self.dps + 40) as ctx:
            r = ctx.sqrt(to_ctx(ctx, self.slit[4]))
            sides = [to_ctx(ctx, v) * r for v in self.slit[:4]]
            ang = [to_ctx(ctx, v) for v in self.angles]
            return _printed(label, swap)(ctx, *sides, *ang), ctx


def printed_rows(points, dps):
    """Rows for the printed derivative and area formulas of SM Sec. II on measured voids."""
    specs = PRINTED_ROWS
    rows = {lab: Row(lab, what) for lab, what in specs}
    ok, why = available("sqk_symbolic.slit", "PRINTED")
    if not ok:
        for r in rows.values():
            r.available, r.unavailable_reason = False, why
        return list(rows.values())
    num_ok, _ = available("numeric.slits.slit", "Slit")
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        if x == 1 or tag.endswith("x-lower"):
            continue
        if s.K == 0:
            for r in rows.values():
                r.skipped += 1  # spherical forms in scaled lengths: 0/0 at K = 0
            continue
        m = attempt(rows["eq:supp-sp-dg (angles)"], lambda: _Measured(s, x, dps), tag, "ref")
        if m is None:
            continue
        sl = num_slit(s) if num_ok else None

        def add(label, sym, ref, num=None, floor=0):
            row = rows[label]
            try:
                vals = {"sym": sym(), "ref": ref()}
                if num is not None and sl is not None:
                    vals["num"] = num()
            except Exception as exc:  # noqa: BLE001 -- reported in the table
                row.failures.append(f"at {tag}: {type(exc).__name__}: {exc}")
                return
            row.samples += 1
            compare(row, vals, floor, tag)

        def sym_of(label, f=lambda v, ctx: v):
            def run():
                v, ctx = m.printed(label)
                return result(f(v, ctx), dps + 10)
            return run

        def ratio(k1, k2):
            with working(dps + 10) as ctx:
                return result(to_ctx(ctx, m.d_dalpha(k1)) / to_ctx(ctx, m.d_dalpha(k2)), dps + 10)

        add("eq:supp-sp-dAlpha-dGamma", sym_of("eq:supp-sp-dAlpha-dGamma"), lambda: m.d_dalpha(2))
        add("eq:supp-sp-dBeta-dDelta", sym_of("eq:supp-sp-dBeta-dDelta"), lambda: ratio(3, 1))

        def num_dbda():
            # d beta/d alpha = gbar' sin(alpha)/sin(beta); beta -> pi near the compact state,
            # so the angles are taken with twice the digits (sin of a rounded beta)
            d2 = 2 * dps + 20
            a_, b_, _, _ = sl.angles(x, dps=d2)
            with working(d2) as ctx:
                v = to_ctx(ctx, sl.gbar_prime(x, dps=dps + 5)) * ctx.sin(to_ctx(ctx, a_)) \
                    / ctx.sin(to_ctx(ctx, b_))
                return result(v, dps)
        add("eq:supp-sp-dBeta-dAlpha", sym_of("eq:supp-sp-dBeta-dAlpha"), lambda: m.d_dalpha(1),
            num_dbda)
        ref1 = {}

        def ref_gp():
            if "v" not in ref1:
                ref1["v"] = ref_slit(s, x, 1, dps)
            return ref1["v"]
        add("eq:supp-sp-dg (angles)", sym_of("eq:supp-sp-dg"), ref_gp,
            lambda: sl.gbar_prime(x, dps=dps))
        def neg(v):
            with working(dps + 10) as ctx:
                return result(-to_ctx(ctx, v), dps + 10)
        add("eq:sp-dfi", sym_of("eq:sp-dfi"), lambda: neg(ref_gp()),
            lambda: neg(sl.gbar_prime(x, dps=dps)))

        def sym_ddg():
            k, ctx = m.printed("eq:kgbar")
            br, _ = m.printed("eq:supp-sp-ddg-bracket")
            return result(k * br, dps + 10)
        add("eq:kgbar*eq:supp-sp-ddg", sym_ddg, lambda: ref_slit(s, x, 2, dps),
            lambda: sl.gbar_second(x, dps=dps))

        def sym_sum():
            ta, ctx = m.printed("eq:supp-tanSalpha2")
            tg, _ = m.printed("eq:supp-tanSalpha2", swap=True)
            # tan(K S/2) = num/den with K S/2 in (0, pi): K S/2 is the angle of (den, num)
            r = ctx.sqrt(to_ctx(ctx, s.K))
            A, B, C, D = (to_ctx(ctx, v) * r for v in s.sides)
            al, ga = to_ctx(ctx, m.angles[0]), to_ctx(ctx, m.angles[2])
            KSa = 2 * ctx.atan2(ctx.tan(A / 2) * ctx.tan(D / 2) * ctx.sin(al),
                                1 + ctx.tan(A / 2) * ctx.tan(D / 2) * ctx.cos(al))
            KSg = 2 * ctx.atan2(ctx.tan(B / 2) * ctx.tan(C / 2) * ctx.sin(ga),
                                1 + ctx.tan(B / 2) * ctx.tan(C / 2) * ctx.cos(ga))
            # the printed tan(K S/2) (PRINTED transcription) must be the tangent of these
            for t, KS in ((ta, KSa), (tg, KSg)):
                if abs(t - ctx.tan(KS / 2)) > ctx.mpf(10) ** (-dps) * (1 + abs(t)):
                    raise ValueError("printed eq:supp-tanSalpha2 differs from tan(K S/2)")
            return result(2 * ctx.pi + KSa + KSg, dps + 10)

        def ref_sum():
            with working(dps + 10) as ctx:
                return result(sum(to_ctx(ctx, v) for v in m.angles), dps + 10)
        add("eq:supp-sp-id", sym_sum, ref_sum, floor=1)

        def sym_id2():
            Aa, ctx = m.printed("eq:supp-sp-dS_alpha")
            Bg, _ = m.printed("eq:supp-sp-dS_gamma")
            r = ctx.sqrt(to_ctx(ctx, s.K))
            A, B, C, D = (ctx.sin(to_ctx(ctx, v) * r) for v in s.sides)
            al, be, ga, de = (ctx.sin(to_ctx(ctx, v)) for v in m.angles)
            return result((C * D * de + A * B * be) / (Bg * A * D * al + Aa * B * C * ga), dps + 10)
        add("eq:supp-sp-id-2", sym_id2, lambda: mpmath.mpf(1), floor=1)
    for r in rows.values():
        r.notes.append("sym = paper's printed formula (sqk_symbolic.slit.PRINTED) at the measured "
                       "angles; ref = mpmath.diff of measured angles / gbar")
        break
    return list(rows.values())

