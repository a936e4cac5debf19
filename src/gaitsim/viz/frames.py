"""The paper's Fig. 7: superimposed side views of the walking body at evenly spaced instants.

Each segment is drawn as its frustum's silhouette seen from the side: the axis projected on the
sagittal (x, z) plane, widened by the diameters at its ends.  Segment poses come from the
model's kinematics (biorbd), the frusta from the subject (body/outline.py).
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from gaitsim.body.outline import Frustum, outline
from gaitsim.dynamics import Model

FRAMES = 10  # instants drawn per figure
# Shared by the animation and the viewer: each side's colour (the trunk grey) and the length of
# a ground reaction force's arrow.
COLOURS = {"r": "#1f77b4", "l": "#ff7f0e", None: "#999999"}
ARROW_PER_BW = 0.6  # m of arrow per body weight


@lru_cache(maxsize=4)
def _axes_function(model: Model) -> ca.Function:
    """q (n_q) -> the world positions (3 x 2 per frustum) of every frustum's axis ends."""
    sym = ca.MX.sym("q", model.n_q)
    ends = []
    for f in outline(model.subject):
        rt = model.biorbd.globalJCS(sym, model.segment_index(f.segment)).to_mx()
        ends += [rt[:3, :3] @ ca.DM(point) + rt[:3, 3] for point in f.ends]
    return ca.Function("axes", [sym], [ca.horzcat(*ends)]).expand()


def segment_axes(model: Model, q: np.ndarray) -> dict[str, np.ndarray]:
    """Per frustum (by segment name), the world positions (n, 2, 3) of its axis' two ends at
    the poses q (n, n_q) [m]."""
    frusta = outline(model.subject)
    values = np.array(_axes_function(model).map(len(q))(np.asarray(q).T))
    values = values.reshape(3, len(q), len(frusta), 2)
    return {f.segment: values[:, :, k, :].transpose(1, 2, 0) for k, f in enumerate(frusta)}


def silhouette(ends: np.ndarray, frustum: Frustum, plane=(0, 2)) -> np.ndarray:
    """The view on a plane of two world axes (default x, z: the side view) of a frustum whose
    axis runs between ends (2, 3): the axis projected, widened by the end diameters."""
    a, b = ends[0, list(plane)], ends[1, list(plane)]
    axis = b - a
    length = np.hypot(*axis)
    normal = np.array([-axis[1], axis[0]]) / length if length > 0 else np.array([0.0, 1.0])
    r1, r2 = frustum.d1 / 2, frustum.d2 / 2
    return np.array([a + r1 * normal, b + r2 * normal, b - r2 * normal, a - r1 * normal])


def frames_figure(model: Model, t: np.ndarray, q: np.ndarray, span: float,
                  title: str = "") -> Figure:
    """FRAMES side views evenly spaced over the last ``span`` seconds of (t, q), the earliest
    darkest, over the ground line (the paper's Fig. 7)."""
    start = max(t[0], t[-1] - span)
    picks = np.searchsorted(t, np.linspace(start, t[-1], FRAMES))
    picks = np.minimum(picks, len(t) - 1)
    axes = segment_axes(model, q[picks])
    frusta = outline(model.subject)
    x = np.concatenate([a[:, :, 0].ravel() for a in axes.values()])
    z = np.concatenate([a[:, :, 2].ravel() for a in axes.values()])
    width, height = x.max() - x.min() + 0.3, z.max() + 0.25
    fig = Figure(figsize=(min(16.0, 1.2 + 3.2 * width), 1.0 + 3.2 * height), layout="constrained")
    ax = fig.add_subplot()
    colours = colormaps["viridis"](np.linspace(0.05, 0.85, FRAMES))
    for k in range(FRAMES):
        for f in frusta:
            left = f.side == "l"
            ax.add_patch(Polygon(silhouette(axes[f.segment][k], f), closed=True,
                                 facecolor=(*colours[k][:3], 0.10 if left else 0.25),
                                 edgecolor=colours[k], lw=0.8, ls="--" if left else "-"))
    ax.axhline(0.0, color="0.3", lw=1.2)
    ax.set_xlim(x.min() - 0.15, x.max() + 0.15)
    ax.set_ylim(-0.05, z.max() + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x, walking direction [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(title or f"The walk seen from the side, {FRAMES} instants over the last "
                 f"{t[-1] - start:.2f} s, earliest darkest (left leg dashed)", fontsize=10)
    return fig
