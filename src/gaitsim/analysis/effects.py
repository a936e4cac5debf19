"""What one walk did, as the few numbers a sweep compares across its runs (gaitsim
sensitivity): whether and when it fell, speed, drift, the vertical GRF's peaks and their
timing, the supporting effort, the joints' torques and work (analysis/energy.py)."""

from __future__ import annotations

import numpy as np

from gaitsim.analysis.validation import FOOT, VALIDATE_SKIP, normalised, windows

# name: (unit, description); the order of the tables' columns
EFFECTS = {
    "walked_s": ("s", "time walked before a fall (the whole walk if none)"),
    "speed_m_per_s": ("m/s", "mean forward speed"),
    "heading_drift_deg": ("deg", "heading drift"),
    "lateral_drift_m": ("m", "lateral drift"),
    "fz_loading_bw": ("BW", "vertical GRF's loading peak (mean stance of both feet)"),
    "fz_loading_at_percent": ("% stance", "timing of the loading peak"),
    "fz_push_off_bw": ("BW", "vertical GRF's push-off peak"),
    "fz_push_off_at_percent": ("% stance", "timing of the push-off peak"),
    "grf_difference_percent_bw": ("% BW", "RMS difference of the mean vertical and fore-aft "
                                  "stance curves from the nominal walk's"),
    "support_rms_percent_bw": ("% BW", "RMS of the supporting force"),
    "torque_rms_n_m": ("N m", "RMS of the joints' actuator torques"),
    "positive_work_j": ("J", "the joints' positive work per stride"),
    "cost_of_transport": ("1", "mechanical cost of transport"),
}


def stance_curves(result, weight: float) -> dict[str, list] | None:
    """The mean vertical and fore-aft stance curves [BW] of each foot after the start's
    transient, or None when a foot has no complete stance."""
    out = {}
    for i, foot in enumerate(FOOT):
        spans = windows(result.t, result.grf[:, i, 2], VALIDATE_SKIP)
        if not spans:
            return None
        mean = normalised(result.t, result.grf[:, i, :], spans).mean(axis=0) / weight
        out[foot] = {"vertical": mean[:, 2].tolist(), "fore_aft": mean[:, 0].tolist()}
    return out


def walk_effects(result, summary: dict) -> dict:
    """The EFFECTS of a walk that can be had without the nominal walk, and its stance curves
    (for grf_difference, :func:`grf_difference`)."""
    walked = float(result.t[-1] - result.t[0]) if len(result.t) else 0.0
    curves = stance_curves(result, result.weight)
    out = {"status": result.status, "message": result.message, "walked_s": walked,
           "speed_m_per_s": summary["mean_speed_m_per_s"],
           "heading_drift_deg": summary["heading_drift_deg"],
           "lateral_drift_m": summary["lateral_drift_m"], "curves": curves}
    if curves is not None:
        vertical = np.mean([curves[f]["vertical"] for f in FOOT], axis=0)
        half = len(vertical) // 2
        loading, push_off = int(np.argmax(vertical[:half])), half + int(np.argmax(vertical[half:]))
        step = 100.0 / (len(vertical) - 1)
        out |= {"fz_loading_bw": float(vertical[loading]), "fz_loading_at_percent": loading * step,
                "fz_push_off_bw": float(vertical[push_off]),
                "fz_push_off_at_percent": push_off * step}
    force = result.supporting_wrench[:, :3]
    out["support_rms_percent_bw"] = float(100 * np.sqrt(np.mean(np.sum(force ** 2, axis=1)))
                                          / result.weight)
    energy = summary.get("energy") or {}
    if energy.get("strides"):
        out |= {"torque_rms_n_m": energy["torque_rms_n_m"],
                "positive_work_j": energy["positive_work_per_stride_j"],
                "cost_of_transport": energy["cost_of_transport"]}
    return out


def grf_difference(curves: dict | None, nominal: dict | None) -> float | None:
    """RMS difference [% BW] of the vertical and fore-aft mean stance curves of both feet from
    the nominal walk's."""
    if curves is None or nominal is None:
        return None
    squares = [(np.asarray(curves[f][c]) - np.asarray(nominal[f][c])) ** 2
               for f in FOOT for c in ("vertical", "fore_aft")]
    return float(100 * np.sqrt(np.mean(squares)))
