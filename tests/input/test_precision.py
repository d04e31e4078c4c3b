"""Private precision contexts: results keep their digits and the caller's mpmath is untouched."""
import threading

import mpmath
import pytest
import sympy as sp

from numeric.input.precision import check_dps, result, to_ctx, working


def test_result_keeps_digits_at_low_global_precision():
    with mpmath.workdps(10):
        with working(100) as ctx:
            r = result(ctx.pi, 100)
        assert mpmath.mp.dps == 10
    with mpmath.workdps(120):
        assert abs(r - mpmath.pi) < mpmath.mpf(10) ** -99


def test_sympy_exact_input_is_evaluated_at_context_precision():
    with working(80) as ctx:
        v = to_ctx(ctx, sp.pi / 7)
        assert abs(v - ctx.pi / 7) < ctx.mpf(10) ** -85


def test_nested_contexts_are_independent():
    with working(20) as outer:
        p = outer.prec
        with working(200) as inner:
            assert inner.prec > p
        assert outer.prec == p


def test_threads_do_not_share_precision():
    errors = []

    def job(dps):
        # the reference is a context of this thread's own: ``mpmath.workdps`` on the shared
        # global context is not thread safe (four threads entering and leaving it can leave
        # ``mpmath.mp`` at another thread's precision)
        ref = mpmath.MPContext()
        ref.dps = dps + 20
        for _ in range(50):
            with working(dps) as ctx:
                v = result(ctx.sqrt(2), dps)
            err = abs(ref.mpf(v) - ref.sqrt(2))
            if err > ref.mpf(10) ** (1 - dps):
                errors.append((dps, err))

    ts = [threading.Thread(target=job, args=(d,)) for d in (15, 100, 15, 100)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors


@pytest.mark.parametrize("bad", [0, -3, 1.5, "50", True])
def test_bad_dps(bad):
    with pytest.raises(ValueError):
        check_dps(bad)


def test_fraction_input_is_exact():
    from fractions import Fraction
    with working(60) as ctx:
        v = to_ctx(ctx, Fraction(1, 3))
        assert abs(3 * v - 1) < ctx.mpf(10) ** -70
