"""Pushes on the lower trunk (control/push.py): the impulse they give is exactly F dt, they add
up, and bad ones are refused with the option named."""

import json

import numpy as np
import pytest

import gaitsim
from gaitsim.body.skeleton import N_Q
from gaitsim.cli import main
from gaitsim.common.errors import InputError
from gaitsim.common.physics import GRAVITY
from gaitsim.control.driving import DrivingTorques
from gaitsim.control.push import Push, changes, force_at
from gaitsim.control.stabilisers import Stabilisers
from gaitsim.control.support import SupportingWrench
from gaitsim.dynamics import ModelParameters
from gaitsim.simulate import IntegratorSettings, simulate
from gaitsim.walking.scenarios import HeldPose

FREE = ModelParameters(driving=DrivingTorques(on=False), support=SupportingWrench.off(),
                       stabilisers=Stabilisers.off(), contact_on=False)
PUSHES = (Push(start=0.1, duration=0.2, fx=100.0, fy=-50.0, fz=200.0),
          Push(start=0.2, duration=0.25, fx=-30.0))


def test_the_pushes_force_over_time():
    assert changes(PUSHES) == [0.1, 0.2, 0.30000000000000004, 0.45]
    np.testing.assert_array_equal(force_at(PUSHES, 0.15), [100.0, -50.0, 200.0])
    np.testing.assert_array_equal(force_at(PUSHES, 0.25), [70.0, -50.0, 200.0])
    np.testing.assert_array_equal(force_at(PUSHES, 0.35), [-30.0, 0.0, 0.0])
    np.testing.assert_array_equal(force_at(PUSHES, 0.45), [0.0, 0.0, 0.0])


def test_a_free_body_gains_exactly_the_pushes_impulse(compiled):
    """In flight, with nothing else acting but gravity: m dv_com = sum F dt - m g t e_z."""
    x0 = np.zeros(2 * N_Q)
    x0[2] = 1.5
    settings = IntegratorSettings(rtol=1e-12, atol=1e-12, max_step=0.01)
    result = simulate(compiled, x0, FREE, HeldPose(np.zeros(N_Q)), 0.6, settings,
                      progress=False, pushes=PUSHES)
    assert result.complete, result.message
    momentum = compiled.model.energy_function()
    start, end = (np.array(momentum(result.q[i], result.qdot[i])[2]).ravel() for i in (0, -1))
    mass = compiled.model.subject.segment_mass
    impulse = sum(p.force * p.duration for p in PUSHES)
    expected = start + impulse - np.array([0.0, 0.0, mass * GRAVITY * 0.6])
    np.testing.assert_allclose(end, expected, rtol=0, atol=1e-8 * mass)
    assert result.parameters["pushes"][0]["fx"] == 100.0


@pytest.mark.parametrize("text, reason", [("1,0.1,0,150", "START,DURATION"),
                                          ("1,0,0,0,0", "duration"),
                                          ("1,0.1,1e5,0,0", "fx"), ("a,b,c,d,e", "START")])
def test_a_bad_push_exits_2_naming_it(tmp_path, capsys, text, reason):
    out = tmp_path / "w"
    assert main(["walk", "--push", text, "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--push" in err and reason in err
    assert not out.exists()
    with pytest.raises(InputError):
        Push(start=-1.0)


def test_a_walk_records_its_pushes(tmp_path, compiled):
    out = tmp_path / "pushed"
    assert main(["walk", "--duration", "2", "--push", "1.0,0.1,0,50,0", "--out", str(out),
                 "--quiet"]) == 0
    doc = json.loads((out / "summary.json").read_text())
    assert doc["parameters"]["pushes"] == [{"start": 1.0, "duration": 0.1, "fx": 0.0,
                                            "fy": 50.0, "fz": 0.0}]
    pushed = gaitsim.Walk().run(2.0, pushes=(Push(1.0, 0.1, fy=50.0),))
    plain = gaitsim.Walk().run(2.0)
    before = pushed.t < 1.0
    np.testing.assert_array_equal(pushed.q[before], plain.q[before])
    assert not np.array_equal(pushed.q[-1], plain.q[-1])
