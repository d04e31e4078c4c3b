"""The feasible range [-1, c_r] of a whole tessellation (numeric.patterns.states.feasible_range,
``Tessellation.feasible_range``) and the errors that name it (deploy, energy_path, sqk pattern).

Independent check: c_r is found again by bisection on whether the public ``deploy`` succeeds
(not on the propagation that ``feasible_range`` bisects), and compared with the values stated
in the issue "Energy and deployment at scale, with physically admissible paths" (side 1,
K = 1, kb = 0.4, kd = 0.42: c_r = 0.672 at 5 x 5, 0.108 at 10 x 10, -0.522 at 20 x 20, three
decimals)."""
import json
import re

import pytest

from numeric.patterns.errors import DeploymentDomainError
from numeric.patterns.overlap import InadmissibleError
from numeric.patterns.pattern import Tessellation
from numeric.patterns.states import feasible_interval, feasible_range

# c_r as stated in the issue (three decimals)
ISSUE_CR = {5: 0.672, 10: 0.108, 20: -0.522}


@pytest.fixture(scope="module")
def patterns():
    return {n: Tessellation.square(n, n, 1, 1, kb=0.4, kd=0.42) for n in ISSUE_CR}


def deploys(tess, c):
    try:
        tess.deploy(c)
        return True
    except DeploymentDomainError:
        return False


def bisect_deploy(tess, tol=1e-9):
    lo, hi = -1.0, 1.0
    assert deploys(tess, lo) and not deploys(tess, hi)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if deploys(tess, mid) else (lo, mid)
    return lo


@pytest.mark.parametrize("n", sorted(ISSUE_CR))
def test_c_r_matches_deploy_bisection_and_the_issue(patterns, n):
    tess = patterns[n]
    lo, hi = tess.feasible_range()
    assert lo == -1.0 and isinstance(hi, float)
    assert abs(hi - bisect_deploy(tess)) < 1e-6
    assert abs(hi - ISSUE_CR[n]) < 5e-4          # the issue's three decimals
    assert feasible_range(tess) == (lo, hi)
    assert feasible_interval(tess)[1] == hi       # the same c_all as the existing function


def test_c_r_shrinks_with_the_pattern(patterns):
    # the tightest slit decides: a larger pattern has more (and tighter) slits
    crs = [patterns[n].feasible_range()[1] for n in sorted(ISSUE_CR)]
    assert crs == sorted(crs, reverse=True)


def test_deploy_beyond_c_r_names_the_range(patterns):
    tess = patterns[20]
    c_r = tess.feasible_range()[1]
    tess.deploy(c_r)                               # the end itself deploys
    for c in (c_r + 1e-6, 0.0, 0.9):
        with pytest.raises(DeploymentDomainError) as info:
            tess.deploy(c)
        msg = str(info.value)
        assert "feasible range [-1, c_r = " in msg and "20 x 20" in msg
        assert repr(c_r) in msg and repr(float(c)) in msg
        assert isinstance(info.value, ValueError)
    with pytest.raises(DeploymentDomainError, match=r"feasible range \[-1, c_r = .*5 x 5"):
        patterns[5].deploy(1.5)


def test_feasible_range_arguments(patterns):
    tess = patterns[5]
    for bad in (0.0, -1e-3, 1.0, "x", None):
        with pytest.raises(ValueError, match="tol"):
            tess.feasible_range(tol=bad)
    # a coarser tolerance brackets the same end
    assert abs(tess.feasible_range(tol=1e-6)[1] - tess.feasible_range()[1]) < 1e-6


def test_sqk_pattern_prints_the_feasible_range(capsys, patterns):
    from numeric.tools.pattern_cli import main

    assert main(["pattern", "--M", "5", "--N", "5", "--side", "1", "--K", "1", "--kb", "0.4",
                 "--kd", "0.42", "--quiet"]) == 0
    info = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    lo, hi = info["feasible_range"]
    assert lo == -1.0 and abs(hi - ISSUE_CR[5]) < 5e-4


def test_sqk_deploy_beyond_names_the_range(capsys):
    from numeric.tools.pattern_cli import main

    code = main(["deploy", "--M", "10", "--N", "10", "--side", "1", "--K", "1", "--kb", "0.4",
                 "--kd", "0.42", "--cos-omega=0.5", "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert re.search(r"feasible range \[-1, c_r = 0\.10\d+\] of this 10 x 10 pattern", err)


def test_energy_path_beyond_c_r_names_the_range(patterns):
    # 5 x 5: the multispring path continues past c_r = 0.672, where the panels interpenetrate
    # (an inadmissible state); the error names the state, the depth and the range
    with pytest.raises(InadmissibleError) as info:
        patterns[5].energy_path([-1, -0.5, 0.0, 0.4, 0.8], progress=False, admissible=True)
    msg = str(info.value)
    assert "cos_omega = 0.8" in msg and "depth" in msg
    assert "feasible range [-1, c_r = 0.67" in msg and "5 x 5" in msg


def test_energy_path_convergence_error_names_the_range(patterns, monkeypatch):
    # a continuation failure (simulated: the path follower gives up) on a path that asks for
    # states beyond c_r names the range; inside the range the error is passed on unchanged
    import numeric.patterns.energy as energy

    def fail(*args, **kw):
        raise energy.ConvergenceError("step size underflow")

    monkeypatch.setattr(energy, "_multispring_path", fail)
    with pytest.raises(energy.ConvergenceError) as info:
        energy.energy_path(patterns[10], [-1, 0.0, 0.5], progress=False)
    msg = str(info.value)
    assert msg.startswith("step size underflow")
    assert "beyond the feasible range [-1, c_r = 0.10" in msg and "10 x 10" in msg
    with pytest.raises(energy.ConvergenceError) as info:
        energy.energy_path(patterns[10], [-1, 0.0], progress=False)
    assert str(info.value) == "step size underflow"
