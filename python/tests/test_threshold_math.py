import math

import pytest

import bfar

ESTIMATORS = [("ca", {}), ("go", {}), ("so", {}), ("os", {"rank": 30}), ("tm", {"trim": (4, 6)})]


@pytest.mark.parametrize(
    "a, expected",
    [(0, 1.0), (0.25, 0.0115), (0.5, 0.0003), (1, 9.5e-7), (2, 2.9e-10), (3, 9.1e-13)],
)
def test_paper_pfa_ub_column(a, expected):
    # CA, 10 training cells per side (+ 2 guard, which do not enter), sum convention.
    got = bfar.pfa_ub(a, estimator="ca", train=10, convention="sum")
    assert got == pytest.approx((1 + a) ** -20, rel=1e-12)
    assert got == pytest.approx(expected, rel=0.015)  # the paper prints 2-3 digits


@pytest.mark.parametrize("estimator, extra", ESTIMATORS)
@pytest.mark.parametrize("convention", ["mean", "sum"])
def test_every_estimator_and_convention(estimator, extra, convention):
    kw = dict(estimator=estimator, train=20, convention=convention, **extra)
    values = [bfar.pfa_ub(a, **kw) for a in (0.0, 0.5, 1.0, 2.0, 4.0)]
    assert values[0] == pytest.approx(1.0)
    assert all(x > y for x, y in zip(values, values[1:]))  # strictly decreasing in a
    for target in (1e-2, 1e-4, 1e-6):
        a = bfar.scale_for_pfa_ub(target, **kw)
        assert bfar.pfa_ub(a, **kw) == pytest.approx(target, rel=1e-9)
    # Pfa = Pfa_ub * exp(-b / mu); Pd at SNR 0 is the Pfa.
    a, b, mu = 1.5, 2.0, 4.0
    assert bfar.pfa(a, b, mu, **kw) == pytest.approx(bfar.pfa_ub(a, **kw) * math.exp(-b / mu))
    assert bfar.pd(a, b, mu, 0.0, **kw) == pytest.approx(bfar.pfa(a, b, mu, **kw))
    assert bfar.pd(a, b, mu, 10.0, **kw) > bfar.pfa(a, b, mu, **kw)


def test_conventions_agree_for_ca():
    # a_mean = a_sum * n for CA.
    assert bfar.pfa_ub(0.5, estimator="ca", train=10, convention="sum") == pytest.approx(
        bfar.pfa_ub(10.0, estimator="ca", train=10, convention="mean")
    )


def test_truncated_window():
    assert bfar.pfa_ub(1.0, estimator="ca", cells=(0, 20)) == pytest.approx((1 + 1 / 20) ** -20)


def test_invalid_arguments():
    with pytest.raises(bfar.ConfigError) as info:
        bfar.pfa_ub(-1.0)
    assert isinstance(info.value, ValueError)
    with pytest.raises(bfar.ConfigError, match="estimator"):
        bfar.pfa_ub(1.0, estimator="xx")
    with pytest.raises(bfar.ConfigError):
        bfar.scale_for_pfa_ub(0.0)
