"""What a walk did: strides, speed, drift, regularity and the supporting effort it needed.

Computed as the samples come (:class:`Strides` takes one chunk at a time and keeps a few
numbers per stride), so that a walk of any length is summarised in bounded memory.
"""

from __future__ import annotations

import numpy as np

from gaitsim.analysis.energy import StrideWork, energy_summary, joint_power, joint_torques
from gaitsim.body.skeleton import index
from gaitsim.control.support import COMPONENTS
from gaitsim.simulate.result import Result

ON = 0.5  # support weight at which a foot counts as landed
MIN_SWING = 0.1  # s: a foot below ON for less than this only tapped the ground (the toes after
# toe-off, say): its landing is no heel strike (a walking swing lasts 0.3 s or more)
STRIDE_RANGE = (0.5, 1.5)  # a stride lasts this many pattern periods; the feet's flicker in a
# fall makes "strides" of a few ms, which a walk that fell or failed does not count
X, Y, YAW = index("lower_trunk_tx"), index("lower_trunk_ty"), index("lower_trunk_yaw")


def heel_strikes(result: Result, foot: int) -> np.ndarray:
    """Times [s] at which a foot's support weight rises through ON after a swing of at least
    MIN_SWING (0 right, 1 left)."""
    w = result.support_weights[:, foot]
    up, _ = landings(result.t, w, None, None)
    return result.t[up]


def landings(t: np.ndarray, w: np.ndarray, previous: float | None,
             lifted: float | None) -> tuple[np.ndarray, float | None]:
    """Indices of the samples at which the support weight w rises through ON after at least
    MIN_SWING below it (previous: w at the sample before t[0], None at a walk's start, whose
    first sample is then no change; lifted: when it last fell below ON, None if not yet), and
    when it last fell below ON by the chunk's end."""
    before = np.concatenate([w[:1] if previous is None else [previous], w[:-1]])
    down = np.flatnonzero((before >= ON) & (w < ON))
    up = np.flatnonzero((before < ON) & (w >= ON))
    kept = []
    for i in np.sort(np.concatenate([down, up])):
        if w[i] < ON:
            lifted = float(t[i])
        elif lifted is None or t[i] - lifted >= MIN_SWING:
            kept.append(i)
    return np.asarray(kept, dtype=int), lifted


class _Sums:
    """Sums over the samples of one stride: time, root coordinates, squared support wrench,
    and the joints' work (analysis/energy.py)."""

    def __init__(self):
        self.n, self.t, self.q, self.support_sq = 0, 0.0, np.zeros(6), np.zeros(6)
        self.work = StrideWork()

    def add(self, t, q, support, power, dt, torque) -> None:
        self.n += len(t)
        self.t += float(t.sum())
        self.q += q.sum(axis=0)
        self.support_sq += (support ** 2).sum(axis=0)
        self.work.add(power, dt, torque)


class Strides:
    """The right foot's strides of a walk, fed chunk by chunk (:meth:`add`); weight [N] of the
    body, for the cost of transport."""

    def __init__(self, weight: float | None = None):
        self.body_weight = weight
        self.strikes: list[float] = []
        self.strike_x: list[float] = []
        self.works: list[StrideWork] = []
        self.last_t: float | None = None
        self.per_stride_rms: list[np.ndarray] = []
        self.means: list[tuple[float, np.ndarray]] = []  # of each complete stride: t, root q
        self.current: _Sums | None = None
        self.ends: list[tuple[float, np.ndarray]] = []   # first and last sample
        self.effort_sq, self.effort_peak, self.n = np.zeros(6), np.zeros(6), 0
        self.weight: float | None = None  # the right foot's support weight at the last sample
        self.lifted: float | None = None  # when the right foot last went below ON

    def add(self, chunk: Result) -> None:
        t, q, s = chunk.t, chunk.q[:, :6], chunk.supporting_wrench
        w = chunk.support_weights[:, 0]
        if not len(t):
            return
        power, torque = joint_power(chunk), joint_torques(chunk)
        dt = np.diff(t, prepend=t[0] if self.last_t is None else self.last_t)
        self.last_t = float(t[-1])
        up, self.lifted = landings(t, w, self.weight, self.lifted)
        edges = [0, *up.tolist(), len(t)]
        for k, (a, b) in enumerate(zip(edges[:-1], edges[1:])):
            if k > 0:
                self._strike(float(t[a]), float(q[a, X]))
            if self.current is not None and b > a:
                self.current.add(t[a:b], q[a:b], s[a:b], power[a:b], dt[a:b], torque[a:b])
        self.effort_sq += (s ** 2).sum(axis=0)
        self.effort_peak = np.maximum(self.effort_peak, np.abs(s).max(axis=0))
        self.n += len(t)
        self.ends = [self.ends[0] if self.ends else (float(t[0]), q[0]), (float(t[-1]), q[-1])]
        self.weight = float(w[-1])

    def _strike(self, time: float, x: float) -> None:
        done = self.current
        if done is not None and done.n:
            self.per_stride_rms.append(np.sqrt(done.support_sq / done.n))
            self.means.append((done.t / done.n, done.q / done.n))
            self.works.append(done.work)
        self.strikes.append(time)
        self.strike_x.append(x)
        self.current = _Sums()

    def summary(self, pattern, status: str = "complete", message: str = "") -> dict:
        """The walk's figures: every length in m, angle in degrees, force in N, torque in N m.
        Drift and speed compare the mean of the first and the last complete stride (not the
        trunk's sway within one); with fewer than two strides, the first and last sample.  A
        walk that fell or failed counts its strides up to the first that is not a stride's
        length (STRIDE_RANGE): the flicker of the feet in the fall is no stride."""
        strides = np.diff(self.strikes)
        if status in ("fell", "failed"):
            low, high = (f * pattern.period for f in STRIDE_RANGE)
            odd = np.flatnonzero((strides < low) | (strides > high))
            strides = strides[:odd[0]] if odd.size else strides
        n = len(strides)
        later = strides[2:]
        duration = self.ends[-1][0] - self.ends[0][0]
        (t_a, first), (t_b, last) = (self.means[0], self.means[n - 1]) if n >= 2 else self.ends
        change = last - first
        effort = {c: {"rms": float(np.sqrt(self.effort_sq[i] / self.n)),
                      "peak": float(self.effort_peak[i]),
                      "per_stride_rms": [float(r[i]) for r in self.per_stride_rms[:n]]}
                  for i, c in enumerate(COMPONENTS)}
        return {
            "status": status, "fell": status == "fell", "message": message,
            "duration_s": float(duration), "strides": int(n),
            "stride_times_s": strides.tolist(),
            "stride_time_cv_after_two": float(np.std(later) / np.mean(later)) if len(later) > 1
            else None,
            "mean_speed_m_per_s": float(change[X] / (t_b - t_a)) if t_b > t_a else 0.0,
            "pattern_speed_m_per_s": float(pattern.coefficients[X, 1]),
            "heading_drift_deg": float(np.degrees(change[YAW])),
            "lateral_drift_m": float(change[Y]),
            "supporting_effort": effort,
            "energy": energy_summary(self.works[:n], self.body_weight,
                                     self.strike_x[n] - self.strike_x[0] if n else 0.0),
            "pattern_balance": getattr(pattern, "provenance", {}).get("balance"),
            "pattern_ground": getattr(pattern, "provenance", {}).get("ground"),
            "pattern_stance": getattr(pattern, "provenance", {}).get("stance"),
            "pattern_adaptation": getattr(pattern, "provenance", {}).get("adaptation"),
        }


def summary(result: Result, pattern, weight: float | None = None) -> dict:
    """:meth:`Strides.summary` of a whole result held in memory (weight [N]: the body's)."""
    strides = Strides(weight)
    strides.add(result)
    return strides.summary(pattern, result.status, result.message)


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
    e = s.get("energy") or {}
    if e.get("strides"):
        cot = e["cost_of_transport"]
        lines.append(f"joints' work per stride: +{e['positive_work_per_stride_j']:.1f} J / "
                     f"{e['negative_work_per_stride_j']:.1f} J, mechanical cost of transport "
                     f"{'n/a' if cot is None else f'{cot:.3f}'}, torque RMS "
                     f"{e['torque_rms_n_m']:.1f} N m")
    if s.get("pattern_balance"):
        b = s["pattern_balance"]
        lines.append(f"pattern balanced: the lateral centre of pressure it needs in single support "
                     f"is {1000 * b['misfit_rms_after']:.1f} mm RMS off the stance foot's midline "
                     f"(measured pattern: {1000 * b['misfit_rms_before']:.0f} mm)")
    if s.get("pattern_stance"):
        f = s["pattern_stance"]
        lines.append(f"trailing foot fitted to the hand-over of the weight: "
                     f"{f['misfit_rms_after_mm']:.1f} mm RMS off in double support (pattern: "
                     f"{f['misfit_rms_before_mm']:.1f} mm), ankle and knee changed by up to "
                     f"{f['correction_max_deg']:.1f} deg")
    if s.get("pattern_adaptation"):
        lines.append("pattern adapted to the body: " + format_adaptation(s["pattern_adaptation"]))
    if s.get("pattern_ground"):
        lines.append("pattern on this body: " + format_ground(s["pattern_ground"]))
    return "\n".join(lines)


def format_adaptation(a: dict) -> str:
    """How far the adaptation moved the pattern (walking/adaptation.py), in one line."""
    moved = ", ".join(f"{name.rsplit('_', 1)[0].replace('_', ' ')} {a['max_deg'][name]:.1f}"
                      for name in a["max_deg"])
    heel, last = a["heel_at_strike_mm"], a["last_point_at_toe_off_mm"]
    slip = a["slip_rms_m_s"]
    return (f"largest changes {moved} deg, trunk height {a['height_max_mm']:.1f} mm, forward "
            f"{a['forward_max_mm']:.1f} mm; at the measured heel strike the heel from "
            f"{heel[0]:.1f} to {heel[1]:.1f} mm above the ground, at the measured toe-off the "
            f"foot from {last[0]:.1f} to {last[1]:.1f} mm; the stance foot slides "
            f"{slip[0]:.3f} m/s (RMS) before, {slip[1]:.3f} after")


def format_ground(g: dict) -> str:
    """Where the fitted pattern puts the right foot against the ground, in one line."""
    deep = g["deepest_mm"]
    line = (f"a foot is down {g['stance_percent']:.1f} % of the stride"
            + (f" (measured {g['measured_stance_percent']:.1f} %)"
               if g["measured_stance_percent"] is not None else "")
            + f"; deepest heel {deep['heel_medial']:.1f} mm, toe {deep['toe']:.1f} mm (static "
            f"penetration {g['static_mm']:.1f} mm)")
    if g.get("at_measured_heel_strike_mm") is not None:
        strike = g["at_measured_heel_strike_mm"]
        line += "; at the measured heel strike the heel is " + _depth_words(
            max(strike["heel_medial"], strike["heel_lateral"]))
    if g["at_measured_toe_off_mm"] is not None:
        line += "; at the measured toe-off the toe is " + _depth_words(
            g["at_measured_toe_off_mm"]["toe"])
    if g.get("swing_clearance_mm") is not None:
        clearance = g["swing_clearance_mm"]
        line += (f"; in swing the foot passes {abs(clearance):.1f} mm "
                 f"{'above' if clearance >= 0 else 'below'} the ground at "
                 f"{g['swing_clearance_percent']:.0f} % of the stride")
    if g.get("implied_force_harmonics_bw"):
        line += ("; its motion needs both feet's vertical force by harmonic of the step "
                 "frequency " + " ".join(f"{a:.3f}" for a in g["implied_force_harmonics_bw"])
                 + " body weights")
    return line


def _depth_words(depth_mm: float) -> str:
    """A point's depth [mm] in words: '3.1 mm deep' or '6.0 mm above the ground'."""
    return f"{abs(depth_mm):.1f} mm {'deep' if depth_mm > 0 else 'above the ground'}"
