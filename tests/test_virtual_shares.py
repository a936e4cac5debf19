"""How the legs share the virtual support (control/virtual.py): by their support weights, or
by the lever rule on where the trunk stands between the feet (SupportingWrench.lever)."""

from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from gaitsim.body.skeleton import index
from gaitsim.body.subject import N_POINTS, load_subject, with_foot
from gaitsim.common.errors import InputError
from gaitsim.control.support import SupportingWrench
from gaitsim.control.virtual import leg_shares, lever_position
from gaitsim.dynamics import pack_parameters
from gaitsim.dynamics.build import compile_model
from gaitsim.dynamics.equations import Model
from gaitsim.walking import default_walk_parameters
from gaitsim.walking.scenarios import stand


def test_the_shares_by_hand():
    floor = 1e-3
    assert leg_shares((1.0, 0.2), 0.3, 0.0) == (1.0 / (1.2 + floor), 0.2 / (1.2 + floor))
    right, left = leg_shares((1.0, 1.0), 0.25, 1.0)  # 1.5 and 0.5
    assert right == pytest.approx(1.5 / (2.0 + floor), rel=1e-15)
    assert left == pytest.approx(0.5 / (2.0 + floor), rel=1e-15)
    right, left = leg_shares((0.5, 1.0), 0.8, 0.5)  # 0.5 x 0.7 and 1.0 x 1.3
    assert right == pytest.approx(0.35 / (1.65 + floor), rel=1e-15)
    assert left == pytest.approx(1.3 / (1.65 + floor), rel=1e-15)


def test_the_lever_position_by_hand():
    def s(trunk):
        return float(lever_position(ca.DM(trunk), ca.DM([0.0, 0.0]), ca.DM([1.0, 0.2])))
    assert s([0.3, 0.5]) == pytest.approx(0.4 / (1.04 + 1e-6), rel=1e-15)
    assert s([-1.0, 0.0]) == 0.05 and s([2.0, 0.0]) == 0.95  # beyond a foot: kept within


def test_the_heelpad_foot_walks_by_the_lever_rule_and_the_others_not():
    assert default_walk_parameters("heelpad").support.lever == 1.0
    assert default_walk_parameters("paper").support.lever == 0.0
    assert default_walk_parameters("toes").support.lever == 0.0
    with pytest.raises(InputError, match="support.lever"):
        SupportingWrench(lever=1.5)
    assert SupportingWrench(lever=0.5).from_outside(["x"]).lever == 0.5


def _virtual(compiled, x, params, pattern, lever):
    """The legs' virtual torques (15,) at state x, and the shares computed by hand."""
    p = pack_parameters(replace(params, support=replace(params.support, lever=lever)),
                        pattern, 0.0)
    out = compiled.evaluate_outputs(np.zeros(1), x[None], p)
    weights, pos = out["weights"][0], out["positions"][0]  # pos: (10, 3)
    right, left = pos[:N_POINTS // 2, :2].mean(axis=0), pos[N_POINTS // 2:, :2].mean(axis=0)
    d = left - right
    s = np.clip(np.dot(x[:2] - right, d) / (np.dot(d, d) + 1e-6), 0.05, 0.95)
    return out["virtual"][0], np.array(leg_shares(weights, s, lever)), s, weights


def test_the_model_shares_the_wanted_wrench_by_the_rule():
    """Standing on both feet, set 2.7 cm to one side under the trunk, 3 mm below its target.
    Each leg's torques alone come from the same state with the other foot lifted (its share
    then 0): in double support, at lever 0, 0.5 and 1, the model's virtual torques are those
    two times the shares computed by hand from the state."""
    compiled = compile_model(Model(with_foot(load_subject(), "heelpad")))
    x, params, pattern = stand(compiled.model.subject, default_walk_parameters("heelpad"))
    x[index("hip_adduction_r")] += 0.03  # both feet 2.7 cm to one side of the trunk
    x[index("hip_adduction_l")] -= 0.03  # (the left's axis is mirrored)
    x[2] -= 0.003
    legs = []
    for side in ("l", "r"):  # lift the other foot: the right leg's torques, then the left's
        lifted = x.copy()
        lifted[index(f"knee_flexion_{side}")] += 0.8
        torques, shares, _, weights = _virtual(compiled, lifted, params, pattern, 0.0)
        assert weights[0 if side == "l" else 1] > 0.99 and weights[1 if side == "l" else 0] == 0
        legs.append(torques / shares.max())
    scale = np.abs(legs[0]).max()
    assert scale > 1.0  # the legs do push
    found = {}
    for lever in (0.0, 0.5, 1.0):
        torques, shares, s, weights = _virtual(compiled, x, params, pattern, lever)
        assert abs(s - 0.5) > 0.05 and np.all(weights > 0.5)  # off centre, both in support
        assert np.abs(torques - shares[0] * legs[0] - shares[1] * legs[1]).max() < 1e-9 * scale
        found[lever] = shares
    nearer = 1 if s > 0.5 else 0
    assert found[1.0][nearer] > found[0.5][nearer] > found[0.0][nearer] + 0.05
