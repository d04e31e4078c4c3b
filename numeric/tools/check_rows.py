"""``sqk check`` rows of the closed forms: slit function, its derivatives and limits, loop
function, Moebius forms and compatible states.

Each row compares, at the sample points of :mod:`numeric.tools.samples`, the SymPy closed
form (:mod:`numeric.tools.check_sym`), the independent 3D-vector reference and the numeric
layer (:mod:`numeric.tools.check_refs`):

* :func:`slit_row` -- gbar = cos(beta) (sp-cos-1), gbar' (eq:supp-sp-dg), gbar''
  (eq:supp-sp-ddg), and their exact limits at the compact state x = 1;
* :func:`angles_row` -- Slit.angles (eq:supp-sp-cos-1, eq:supp-sp-cos-2) against measured
  angles;
* :func:`tf_row` -- gbar'' in the ellipse (t^f) form eq:supp-sp-ddgp;
* :func:`loop_row` -- g = g1 o g2 o g3 o g4 (eq:supp-sp-gi, eq:sp-comp), g' (eq:supp-sp-dgi),
  g'' (eq:supp-sp-ddgi), and g'(-1) at the compact state;
* :func:`mobius_slit_row`, :func:`mobius_row` -- eq:sp-gei-para and eq:sp-para-loop;
* :func:`roots_row` -- Loop.compatible_states (roots of eq:sp-comp, Theorem 1).
"""
from __future__ import annotations

import mpmath

from numeric.input.precision import result, to_ctx, working
from numeric.slits import reference as _ref
from numeric.tools import samples
from numeric.tools.check_refs import num_loop, num_slit, ref_digits, ref_loop, ref_slit
from numeric.tools.check_sym import (chain_sym, loop_width, slit_width, sym_ellipse, sym_exact,
                                     sym_loop, sym_mobius, sym_mobius_map, sym_slit, sym_value)
from numeric.tools.check_table import (Row, attempt, available, compare, sym_attempt,
                                       sym_num_row)

__all__ = ["slit_row", "angles_row", "tf_row", "loop_row", "mobius_row", "mobius_slit_row",
           "roots_row"]


_SLIT_METHODS = {0: "gbar", 1: "gbar_prime", 2: "gbar_second"}


def slit_row(label, what, n, points, dps, compact):
    """gbar and its derivatives: sym (sqk_symbolic.loop), ref, num (Slit)."""
    row, sym_ok, num_ok = sym_num_row(label, what, ("sqk_symbolic.loop", _SLIT_METHODS[n]),
                                       ("numeric.slits.slit", "Slit"))
    if not row.available:
        return row
    floor = 1 if n == 0 else 0
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        at_compact = x == 1
        if compact != at_compact:
            continue
        if n and tag.endswith("x-lower"):
            continue  # gbar' is infinite where alpha or gamma = pi
        vals = {"ref": attempt(row, lambda: ref_slit(s, x, n, dps), tag, "ref")}
        if sym_ok and at_compact:
            vals["sym"] = sym_attempt(row, lambda: sym_exact(_SLIT_METHODS[n], s.args, 1, dps),
                                       tag, s.K)
        elif sym_ok:
            fn = attempt(row, lambda: sym_slit(_SLIT_METHODS[n]), tag, "sym compile")
            if fn is not None:
                vals["sym"] = sym_attempt(row, lambda: sym_value(
                    fn, dps, s.args[:5], x, s.K, s.sides, 1, slit_width(s)), tag, s.K)
        if num_ok:
            sl = num_slit(s)
            vals["num"] = attempt(row, lambda: getattr(sl, _SLIT_METHODS[n])(x, dps=dps),
                                   tag, "num")
        row.samples += 1
        compare(row, vals, floor, tag)
    if sym_ok and compact:
        row.notes.append("sym: exact limit of sqk_symbolic.loop at x = 1 (SymPy evalf)")
    return row


def angles_row(points, dps):
    """alpha..delta from eq:supp-sp-cos-1/-2 (Slit.angles) against measured angles."""
    row = Row("eq:supp-sp-cos-2", "Slit.angles (alpha, beta, gamma, delta)")
    ok, why = available("numeric.slits.slit", "Slit")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        def refa():
            with working(dps + 10) as ctx:
                dd = ref_digits(ctx, s, to_ctx(ctx, x))
            with working(dd) as ctx:
                alpha = result(ctx.acos(to_ctx(ctx, x)), dd + 10)
            return _ref.reference_angles(*s.args, alpha, dd)
        ra = attempt(row, refa, tag, "ref") if x != 1 else None
        na = attempt(row, lambda: num_slit(s).angles(x, dps=dps), tag, "num")
        if x == 1 and na is not None:
            # compact state: (0, pi, 0, pi) exactly (SM Sec. II, undeployed slit)
            with working(dps + 10) as ctx:
                ra = [0, result(ctx.pi, dps + 10), 0, result(ctx.pi, dps + 10)]
        if ra is None or na is None:
            continue
        row.samples += 1
        for k in range(4):
            compare(row, {"ref": ra[k], "num": na[k]}, 1, f"{tag}[{'abgd'[k]}]")
    return row


def tf_row(points, dps):
    """eq:supp-sp-ddgp (t^f form of gbar'') against the reference gbar'' and Slit.gbar_second."""
    row = Row("eq:supp-sp-ddgp", "gbar'' in the ellipse (t^f) form")
    ok, why = available("sqk_symbolic.ellipse", "gbar_second_tf")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row
    num_ok, _ = available("numeric.slits.slit", "Slit")
    for p in points:
        s, x, tag = p.slit, p.x, p.tag
        if x == 1 or tag.endswith("x-lower"):
            continue
        vals = {"ref": attempt(row, lambda: ref_slit(s, x, 2, dps), tag, "ref"),
                "sym": attempt(row, lambda: sym_ellipse(s, x, dps), tag, "sym")}
        if num_ok:
            vals["num"] = attempt(row, lambda: num_slit(s).gbar_second(x, dps=dps), tag, "num")
        row.samples += 1
        compare(row, vals, 0, tag)
    return row



def loop_row(label, what, n, lpoints, dps, compact):
    """The loop function (n = 0) or its n-th derivative: sym (sqk_symbolic.loop, the chain
    rule for n > 0), ref (chained reference, mpmath.diff), num (Loop)."""
    row, sym_ok, num_ok = sym_num_row(
        label, what, ("sqk_symbolic.loop", "loop_function" if n == 0 else "gbar_prime"),
        ("numeric.slits.loop", "Loop"))
    if not row.available:
        return row
    floor = 1 if n == 0 else 0
    for p in lpoints:
        slits, x, tag = p.loop.slits, p.x, p.tag
        if (x == -1) != compact:
            continue
        if n and tag.endswith("x-lower"):
            continue
        vals = {"ref": attempt(row, lambda: ref_loop(slits, x, n, dps), tag, "ref")}
        if sym_ok:
            if n == 0:
                def sym0():
                    fn = sym_loop()
                    flat = [v for s in slits for v in s.sides]
                    return sym_value(fn, dps, (*flat, p.loop.K), x, p.loop.K, flat, -1,
                                     loop_width(slits))
                vals["sym"] = sym_attempt(row, sym0, tag, p.loop.K)
            else:
                vals["sym"] = sym_attempt(row, lambda: chain_sym(slits, x, n, dps), tag,
                                           p.loop.K)
        if num_ok:
            def num():
                lp = num_loop(slits)
                return lp(x, dps=dps) if n == 0 else lp.derivative(x, n, dps=dps)
            vals["num"] = attempt(row, num, tag, "num")
        row.samples += 1
        compare(row, vals, floor, tag)
    if n and sym_ok:
        row.notes.append("sym: exact limits prod(-gbar_i'(1))" if compact else
                         "sym: chain rule of sqk_symbolic gbar', gbar'' (eq:supp-sp-dgi, -ddgi)")
    return row


def mobius_row(mpoints, dps):
    """The Moebius loop g^e (eq:sp-para-loop): sym (sqk_symbolic.mobius), ref, num
    (numeric.slits.mobius.mobius_loop)."""
    row, sym_ok, num_ok = sym_num_row("eq:sp-para-loop", "Moebius loop g^e (a=c, b=d)",
                                       ("sqk_symbolic.mobius", "mobius_loop"),
                                       ("numeric.slits.mobius", "mobius_loop"))
    if not row.available:
        return row
    for p in mpoints:
        slits, x, tag, K = p.loop.slits, p.x, p.tag, p.loop.K
        pairs = [(s.a, s.b) for s in slits]
        vals = {"ref": attempt(row, lambda: ref_loop(slits, x, 0, dps), tag, "ref")}
        if sym_ok:
            def sym():
                fn = sym_mobius()
                vals_ = [s.a for s in slits] + [s.b for s in slits] + [K]
                return sym_value(fn, dps, vals_, x, K, [v for s in slits for v in s.sides], 2)
            vals["sym"] = sym_attempt(row, sym, tag, K)
        if num_ok:
            from numeric.slits.mobius import mobius_loop
            vals["num"] = attempt(row, lambda: mobius_loop(pairs, K, x, dps=dps), tag, "num")
        row.samples += 1
        compare(row, vals, 1, tag)
    return row



def mobius_slit_row(mpoints, dps):
    """eq:gei / eq:sp-gei-para: one Moebius slit maps cos(beta_{i+1}) = y to
    g^e_i(y) = gbar(-y) (eq:supp-sp-gi) -- sym: sqk_symbolic.mobius.mobius_map."""
    row, sym_ok, num_ok = sym_num_row("eq:sp-gei-para",
                                       "one Moebius slit g^e_i(y) = gbar(-y; a, b, a, b)",
                                       ("sqk_symbolic.mobius", "mobius_map"),
                                       ("numeric.slits.slit", "Slit"))
    if not row.available:
        return row
    for p in mpoints:
        for i, s in enumerate(p.loop.slits):
            y = p.x if i == 0 else -p.x * 0.5  # two feasible inputs per loop (|y| <= 1)
            tag = f"{p.tag}/slit{i + 1}/y={y:.3g}"
            vals = {"ref": attempt(row, lambda: ref_slit(s, -y, 0, dps), tag, "ref")}
            if sym_ok:
                vals["sym"] = sym_attempt(row, lambda: sym_value(
                    sym_mobius_map(), dps, (s.a, s.b, s.K), y, s.K, s.sides, 2), tag, s.K)
            if num_ok:
                vals["num"] = attempt(row, lambda: num_slit(s).gbar(-y, dps=dps), tag, "num")
            row.samples += 1
            compare(row, vals, 1, tag)
            if i == 1:
                break
    return row


def roots_row(loops, dps):
    """Compatible states (roots of eq:sp-comp) from Loop.compatible_states: -1 is a root,
    at most two roots (Theorem 1), a second root exactly when the independent criterion
    (g'(-1) < 1 and g(c_r) >= c_r, cosine-rule chain of numeric.tools.samples) says so, and the
    reference loop function maps each root to itself."""
    row = Row("eq:sp-comp", "Loop.compatible_states: g(x*) = x*")
    ok, why = available("numeric.slits.loop", "Loop")
    if not ok:
        row.available, row.unavailable_reason = False, why
        return row

    with working(dps) as ctx:
        one = result(ctx.mpf(10) ** (-dps + 2), dps)
    for lc in loops:
        tag = lc.tag
        try:
            roots = num_loop(lc.slits).compatible_states(dps=dps)
        except ValueError as exc:
            if type(exc).__name__ == "FloppyLoopError":
                row.skipped += 1  # planar parallelograms: g = identity, every x compatible
                continue
            row.failures.append(f"num at {tag}: {exc}")
            continue
        roots = list(roots)  # global mpf carrying dps digits: no re-rounding
        row.samples += 1
        if len(roots) > 2:
            row.failures.append(f"{tag}: {len(roots)} roots > 2 (Theorem 1)")
        with working(dps + 10) as ctx:
            is_m1 = [abs(to_ctx(ctx, r) + 1) < to_ctx(ctx, one) for r in roots]
        if not any(is_m1):
            row.failures.append(f"{tag}: -1 is not among the roots {roots}")
        second = [r for r, m1 in zip(roots, is_m1) if not m1]
        expect = samples.has_second_state(lc.slits, dps=max(40, dps + 10))
        if bool(second) != expect:
            row.failures.append(f"{tag}: roots {[mpmath.nstr(r, 10) for r in roots]} but the "
                                f"convexity criterion says second state = {expect}")
        for r in second:
            if r >= 1 and all(sl.a == sl.c and sl.b == sl.d for sl in lc.slits):
                continue  # Moebius: x = 1, the second compact state (checked in eq:sp-para-loop)
            gr = attempt(row, lambda: ref_loop(lc.slits, r, 0, dps), tag, "ref")
            if gr is None:
                continue
            try:
                slope = ref_loop(lc.slits, r, 1, dps)
            except (ValueError, ZeroDivisionError):  # root at c_r: infinite slope
                slope = mpmath.mpf(2)
            with working(dps + 10) as ctx:
                res = abs(to_ctx(ctx, gr) - to_ctx(ctx, r))
                den = max(abs(to_ctx(ctx, slope) - 1), ctx.mpf(10) ** -5)
                row.record("num~ref", result(res / den, 20), f"{tag}/root={mpmath.nstr(r, 8)}")
    row.notes.append("num~ref error = |g_ref(x*) - x*| / |g_ref'(x*) - 1| (error of the root x*)")
    return row

