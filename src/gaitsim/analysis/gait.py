"""What a walk did: strides, speed, drift, regularity and the supporting effort it needed."""

from __future__ import annotations

import numpy as np

from ..body.skeleton import index
from ..control.support import COMPONENTS
from ..results.result import Result

ON = 0.5  # support weight at which a foot counts as landed
X, Y, YAW = index("lower_trunk_tx"), index("lower_trunk_ty"), index("lower_trunk_yaw")


def heel_strikes(result: Result, foot: int) -> np.ndarray:
    """Times [s] at which a foot's support weight rises through 0.5 (0 right, 1 left)."""
    w = result.support_weights[:, foot]
    up = np.flatnonzero((w[:-1] < ON) & (w[1:] >= ON)) + 1
    return result.t[up]


def _per_stride(values: np.ndarray, t: np.ndarray, strikes: np.ndarray) -> list[float]:
    return [float(np.sqrt(np.mean(values[(t >= a) & (t < b)] ** 2)))
            for a, b in zip(strikes[:-1], strikes[1:])]


def _stride_means(result: Result, strikes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mid-times and mean root coordinates of the first and the last complete stride, so that
    drift and speed are not read off the trunk's sway within a stride; the run's ends when it
    has fewer than two strides."""
    t, q = result.t, result.q[:, :6]
    if len(strikes) < 3:
        return np.array([t[0], t[-1]]), q[[0, -1]]
    spans = [(strikes[0], strikes[1]), (strikes[-2], strikes[-1])]
    masks = [(t >= a) & (t < b) for a, b in spans]
    return np.array([t[m].mean() for m in masks]), np.array([q[m].mean(axis=0) for m in masks])


def summary(result: Result, pattern) -> dict:
    """The walk's figures: every length in m, angle in degrees, force in N, torque in N m."""
    t = result.t
    strikes = heel_strikes(result, 0)
    strides = np.diff(strikes)
    later = strides[2:]
    duration = t[-1] - t[0]
    (t_a, t_b), (first, last) = _stride_means(result, strikes)
    change = last - first
    effort = {}
    for i, c in enumerate(COMPONENTS):
        s = result.supporting_wrench[:, i]
        effort[c] = {"rms": float(np.sqrt(np.mean(s**2))), "peak": float(np.max(np.abs(s))),
                     "per_stride_rms": _per_stride(s, t, strikes)}
    return {
        "status": result.status, "fell": result.status == "fell", "message": result.message,
        "duration_s": float(duration), "strides": int(len(strides)),
        "stride_times_s": strides.tolist(),
        "stride_time_cv_after_two": float(np.std(later) / np.mean(later)) if len(later) > 1
        else None,
        "mean_speed_m_per_s": float(change[X] / (t_b - t_a)) if t_b > t_a else 0.0,
        "pattern_speed_m_per_s": float(pattern.coefficients[X, 1]),
        "heading_drift_deg": float(np.degrees(change[YAW])),
        "lateral_drift_m": float(change[Y]),
        "supporting_effort": effort,
        "pattern_balance": getattr(pattern, "provenance", {}).get("balance"),
    }


def format_summary(s: dict) -> str:
    """The summary as a few lines of text."""
    cv = s["stride_time_cv_after_two"]
    lines = [
        f"status {s['status']}{': ' + s['message'] if s['message'] else ''}",
        f"{s['strides']} strides in {s['duration_s']:.2f} s, mean speed "
        f"{s['mean_speed_m_per_s']:.3f} m/s (pattern {s['pattern_speed_m_per_s']:.3f}), "
        f"stride-time CV {'n/a' if cv is None else f'{100 * cv:.2f} %'}",
        f"heading drift {s['heading_drift_deg']:.2f} deg, lateral drift "
        f"{s['lateral_drift_m']:.3f} m",
        "supporting effort (RMS / peak): " + ", ".join(
            f"{c} {v['rms']:.1f}/{v['peak']:.1f}" for c, v in s["supporting_effort"].items()),
    ]
    if s.get("pattern_balance"):
        b = s["pattern_balance"]
        lines.append(f"pattern balanced: the lateral centre of pressure it needs in single support "
                     f"is {1000 * b['misfit_rms_after']:.1f} mm RMS off the stance foot's midline "
                     f"(measured pattern: {1000 * b['misfit_rms_before']:.0f} mm)")
    return "\n".join(lines)
