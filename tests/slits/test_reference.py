"""The independent 3D-vector slit: its vertices really have the requested sides.

Measured *distances* between the constructed vertices (not the paper's formulas) are compared
with the requested side lengths; this is what makes the reference usable as a check of the
closed forms elsewhere.
"""
import mpmath
import pytest

from numeric.slits.reference import reference_angles, reference_gbar, slit_points


def _dist(p, q, K):
    with mpmath.workdps(60):
        if K == 0:
            return mpmath.sqrt(sum((x - y) ** 2 for x, y in zip(p, q)))
        r = 1 / mpmath.sqrt(K)
        dot = sum(x * y for x, y in zip(p, q)) / r**2
        cross = [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]]
        return r * mpmath.atan2(mpmath.sqrt(sum(c * c for c in cross)) / r**2, dot)


@pytest.mark.parametrize("K", [mpmath.mpf(1), mpmath.mpf("0.3"), mpmath.mpf(0), mpmath.mpf("1e-20")])
def test_sides_are_as_requested(K):
    a, b, c = mpmath.mpf("0.5"), mpmath.mpf("0.6"), mpmath.mpf("0.7")
    d = a + b - c
    F2, X1, F1, X2 = slit_points(a, b, c, d, K, mpmath.mpf("1.2"), dps=50)
    for (p, q), side in zip([(F2, X1), (X1, F1), (F1, X2), (X2, F2)], (a, b, c, d)):
        with mpmath.workdps(50):
            assert abs(_dist(p, q, K) - side) < mpmath.mpf(10) ** -45


def test_convex_void_angle_sum_exceeds_2pi_on_sphere():
    angles = reference_angles(0.5, 0.6, 0.7, 0.4, 1, 1.2, dps=30)
    with mpmath.workdps(30):
        total = sum(angles)
        assert all(0 < t < mpmath.pi for t in angles)
        assert total > 2 * mpmath.pi  # Girard: spherical excess is positive
    planar = reference_angles(0.5, 0.6, 0.7, 0.4, 0, 1.2, dps=30)
    with mpmath.workdps(30):
        assert abs(sum(planar) - 2 * mpmath.pi) < mpmath.mpf(10) ** -28


def test_outside_domain_raises():
    with pytest.raises(ValueError):
        reference_gbar(0.5, 0.6, 0.7, 0.4, 1, 2.0)
    # alpha near pi puts X1, X2 about a + d = 1.7 apart: sides b + c = 0.3 cannot close it
    with pytest.raises(ValueError):
        reference_angles(0.9, 0.1, 0.2, 0.8, 1, 3.0)
    # near the undeployed state (alpha -> 0, SM Sec. II) the void exists
    assert reference_angles(0.9, 0.1, 0.2, 0.8, 1, 0.01)[1] > 3
