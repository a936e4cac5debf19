"""A trial cut to one step per foot, with measurement noise on its kinematics, still gives a
pattern that walks: subject01's motion cut to one stride (a left heel strike to the right
toe-off, as an overground trial over two plates holds), 1 mm of noise on the pelvis's
translations and 0.5 deg on every angle, fitted with its plates and walked 20 s without
support on subject01's body."""

import numpy as np
import pytest

import gaitsim

MOTION = "opensim_subject01_treadmill/subject01_walk1_ik.mot"
PLATES = "opensim_subject01_treadmill/subject01_walk1_grf_15s.mot"
CUT = (1.2, 2.65)  # s: heel strikes L 1.247, R 1.853, L 2.460; toe-offs L 2.018, R 2.635
TRANSLATIONS = ("pelvis_tx", "pelvis_ty", "pelvis_tz")
NOISE = (0.001, 0.5)  # m, deg: standard deviations


def _noisy_cut(source, out, seed):
    """The motion file cut to CUT with Gaussian noise (NOISE) on every column but time."""
    lines = source.read_text().splitlines()
    end = lines.index("endheader")
    names = lines[end + 1].split("\t")
    rows = np.array([[float(v) for v in line.split()] for line in lines[end + 2:]])
    rows = rows[(rows[:, 0] >= CUT[0]) & (rows[:, 0] <= CUT[1])]
    sd = [0.0] + [NOISE[0] if n in TRANSLATIONS else NOISE[1] for n in names[1:]]
    rows = rows + np.random.default_rng(seed).normal(size=rows.shape) * np.array(sd)
    head = [f"nRows={len(rows)}" if line.startswith("nRows") else line
            for line in lines[:end + 2]]
    out.write_text("\n".join(head + ["\t".join(f"{v:.8f}" for v in row) for row in rows]) + "\n")
    return out


@pytest.mark.acceptance
@pytest.mark.parametrize("adapt", [False, True])
def test_one_noisy_stride_walks_20_s(trials, tmp_path, adapt):
    motion = _noisy_cut(trials / MOTION, tmp_path / "noisy.mot", seed=1)
    fitted = gaitsim.fit_trial(motion, trials / PLATES)
    assert fitted.clock.strides == 1.0
    walk = gaitsim.Walk(pattern=fitted.pattern, height=1.8034, mass=72.6, adapt=adapt)
    result = walk.run(20.0)
    assert result.status == "complete", result.message
    summary = result.summary()
    assert abs(summary["lateral_drift_m"]) < 0.5
