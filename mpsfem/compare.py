"""Compare a simulated history with a reference history.

All errors are relative to the reference amplitude A = max |y_ref| over the compared
window, so cases of different size read on one scale:

    e_max = max_k |y(t_k) - y_ref(t_k)| / A
    e_rms = sqrt(mean_k (y(t_k) - y_ref(t_k))^2) / A
    e_peak = (max y - max y_ref) / max y_ref           (signed)
    e_period = (T - T_ref) / T_ref                     (signed)

The simulation is resampled onto the reference times by linear interpolation; the
period is the mean spacing of upward crossings of the history's mean.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd


def read_series(path, quantity: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, value) of one quantity of a tidy ``t, quantity, value`` CSV."""
    frame = pd.read_csv(path)
    rows = frame[frame["quantity"] == quantity]
    if rows.empty:
        raise KeyError(f"{path}: no quantity {quantity!r} (has {sorted(frame.quantity.unique())})")
    return rows["t"].to_numpy(), rows["value"].to_numpy()


def resample(t: np.ndarray, y: np.ndarray, t_ref: np.ndarray) -> np.ndarray:
    """Linear interpolation of (t, y) onto t_ref; NaN outside the simulated window."""
    return np.interp(t_ref, t, y, left=np.nan, right=np.nan)


def period(t: np.ndarray, y: np.ndarray) -> float:
    """Mean spacing of upward crossings of the mean (interpolated); NaN if fewer than two."""
    z = y - np.mean(y)
    k = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    if len(k) < 2:
        return float("nan")
    crossings = t[k] - z[k] * (t[k + 1] - t[k]) / (z[k + 1] - z[k])
    return float(np.mean(np.diff(crossings)))


def errors(t: np.ndarray, y: np.ndarray, t_ref: np.ndarray, y_ref: np.ndarray) -> dict:
    """Relative max, RMS, peak and period errors of (t, y) against (t_ref, y_ref)."""
    y_on_ref = resample(t, y, t_ref)
    inside = np.isfinite(y_on_ref)
    if inside.sum() < 2:
        raise ValueError("simulation and reference do not overlap in time")
    diff = y_on_ref[inside] - y_ref[inside]
    amplitude = float(np.max(np.abs(y_ref[inside])))
    if amplitude == 0.0:
        raise ValueError("reference amplitude is zero: relative errors are undefined")
    ref_peak = float(np.max(y_ref[inside]))
    ref_period = period(t_ref[inside], y_ref[inside])
    return {
        "amplitude": amplitude,
        "max": float(np.max(np.abs(diff)) / amplitude),
        "rms": float(np.sqrt(np.mean(diff**2)) / amplitude),
        "peak": float((np.max(y_on_ref[inside]) - ref_peak) / ref_peak) if ref_peak else
        float("nan"),
        "period": float(period(t_ref[inside], y_on_ref[inside]) / ref_period - 1.0),
        "samples": int(inside.sum()),
    }


def fitted_order(h: np.ndarray, err: np.ndarray) -> float:
    """Slope p of log(err) = p log(h) + c by least squares (the observed order)."""
    h, err = np.asarray(h, float), np.asarray(err, float)
    keep = (h > 0) & (err > 0) & np.isfinite(err)
    if keep.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(h[keep]), np.log(err[keep]), 1)[0])


def richardson(values, ratio: float = 2.0) -> dict:
    r"""Observed order and Richardson estimate from a quantity on three levels, coarse to
    fine, each refined by ``ratio`` (Roache 1998, *Verification and Validation in
    Computational Science and Engineering*, ch. 5):

    .. math:: p = \frac{\ln|(f_2 - f_1)/(f_3 - f_2)|}{\ln r},\qquad
              f_\infty = f_3 + \frac{f_3 - f_2}{r^p - 1}.

    ``converging`` is true when the successive differences shrink,
    :math:`|f_3 - f_2| < |f_2 - f_1|`, and keep their sign (monotone convergence); otherwise
    p and the estimate are NaN (no asymptotic range is shown by these levels).
    """
    f1, f2, f3 = (float(v) for v in values)
    d1, d2 = f2 - f1, f3 - f2
    out = {"difference_coarse": d1, "difference_fine": d2, "converging": False,
           "order": float("nan"), "extrapolated": float("nan")}
    if np.isfinite(d1) and np.isfinite(d2) and 0.0 < abs(d2) < abs(d1) and d1 * d2 > 0.0:
        p = math.log(abs(d1 / d2)) / math.log(ratio)
        out.update(converging=True, order=p, extrapolated=f3 + d2 / (ratio**p - 1.0))
    return out
