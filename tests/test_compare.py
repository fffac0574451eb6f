"""Error metrics on histories with known answers."""

import numpy as np
import pytest

from mpsfem.compare import errors, fitted_order, period, richardson


def test_identical_histories_have_zero_error():
    t = np.linspace(0, 1, 501)
    y = np.sin(2 * np.pi * 3 * t)
    e = errors(t, y, t, y)
    assert e["max"] == 0 and e["rms"] == 0 and abs(e["period"]) < 1e-12


def test_scaled_history_errors_are_exact():
    t = np.linspace(0, 2, 2001)
    y_ref = np.sin(2 * np.pi * t)
    e = errors(t, 1.1 * y_ref, t, y_ref)
    assert e["max"] == pytest.approx(0.1, rel=1e-6)
    assert e["rms"] == pytest.approx(0.1 / np.sqrt(2), rel=1e-3)
    assert e["peak"] == pytest.approx(0.1, rel=1e-6)


def test_period_of_a_sine():
    t = np.linspace(0, 10, 100001)
    assert period(t, np.sin(2 * np.pi * t / 1.7) + 0.3) == pytest.approx(1.7, rel=1e-6)
    assert np.isnan(period(t[:10], np.sin(t[:10])))


def test_resampling_and_no_overlap():
    t_ref = np.linspace(0, 1, 11)
    t = np.linspace(0, 0.5, 101)
    e = errors(t, 2 * t, t_ref, 2 * t_ref)
    assert e["samples"] == 6 and e["max"] < 1e-12
    with pytest.raises(ValueError, match="do not overlap"):
        errors(t + 5, t, t_ref, t_ref)


def test_fitted_order():
    h = np.array([0.1, 0.05, 0.025])
    assert fitted_order(h, 3 * h**2) == pytest.approx(2.0, abs=1e-12)
    assert np.isnan(fitted_order(h[:1], h[:1]))


def test_richardson_recovers_order_and_limit_of_a_power_law():
    """f(h) = 5 + 2 h^1.5 on h = 4, 2, 1: order 1.5 and the limit 5, exactly; levels whose
    differences grow or change sign show no convergence."""
    h = np.array([4.0, 2.0, 1.0])
    out = richardson(5.0 + 2.0 * h**1.5)
    assert out["converging"]
    assert out["order"] == pytest.approx(1.5, rel=1e-12)
    assert out["extrapolated"] == pytest.approx(5.0, rel=1e-12)
    assert not richardson([1.0, 2.0, 4.0])["converging"]
    assert not richardson([1.0, 2.0, 1.5])["converging"]
    assert np.isnan(richardson([1.0, 2.0, 1.5])["order"])
