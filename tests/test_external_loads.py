"""OpenSim ExternalLoads files: the force columns of each foot as the XML assigns them, on the
shipped out-of-sample trial (Falisse et al. 2019), and bad XML refused with its file named.
With them, every shipped trial file is checked byte for byte against its listed SHA-256."""

import hashlib
import re

import numpy as np
import pytest

from gaitsim.common.errors import InputError
from gaitsim.patterns.forceplates import read_force_plates
from gaitsim.patterns.measurements import read_table

FALISSE = "falisse_subject1_overground"
XML = "External_Loads_gait_14_mtp.xml"
GRF = "GRF_gait_14.mot"


def _stance(plates, side):
    loaded = plates.time[plates.vertical[side] > 20.0]
    return loaded[0], loaded[-1]


def test_the_xml_gives_each_foot_its_plates_columns(trials):
    plates = read_force_plates(trials / FALISSE / XML)
    raw = read_table(trials / FALISSE / GRF)
    np.testing.assert_array_equal(plates.vertical["r"], raw.column("1_ground_force_vy"))
    np.testing.assert_array_equal(plates.vertical["l"], raw.column("ground_force_vy"))
    np.testing.assert_array_equal(plates.free_moment["r"], raw.column("1_ground_torque_y"))
    # the README's stances: left 3.195-3.893 s, right 3.750-4.427 s (1 kHz)
    assert np.allclose(_stance(plates, "l"), (3.195, 3.893), atol=1e-3)
    assert np.allclose(_stance(plates, "r"), (3.750, 4.427), atol=1e-3)
    # the right foot, stepping later, presses further along the walkway than the left
    assert plates.cop["r"][plates.vertical["r"] > 20, 0].mean() > \
        plates.cop["l"][plates.vertical["l"] > 20, 0].mean() + 0.3


def _loads(body="calcn_r", datafile=GRF, extra=""):
    force = ("<ExternalForce name='{n}'><applied_to_body>{b}</applied_to_body>"
             "<force_identifier>{p}ground_force_v</force_identifier>"
             "<point_identifier>{p}ground_force_p</point_identifier>"
             "<torque_identifier>{p}ground_torque_</torque_identifier>{e}</ExternalForce>")
    return ("<OpenSimDocument><ExternalLoads><objects>"
            + force.format(n="Right", b=body, p="1_", e=extra)
            + force.format(n="Left", b="calcn_l", p="", e="")
            + f"</objects><datafile>{datafile}</datafile></ExternalLoads></OpenSimDocument>")


@pytest.mark.parametrize("text, words", [
    ("<OpenSimDocument><ExternalLoads>", "cannot be read as XML"),
    ("<OpenSimDocument/>", "is not an OpenSim ExternalLoads file"),
    (_loads(body="pelvis"), "expected a foot's body ending in _r or _l"),
    (_loads(body="calcn_l"), "one force on each foot"),
    (_loads(datafile="C:\\lab\\missing.mot"), "beside the XML as missing.mot"),
    (_loads(datafile=""), "names no <datafile>"),
    (_loads(extra="<force_expressed_in_body>calcn_r</force_expressed_in_body>"),
     "only the ground's is read"),
])
def test_bad_external_loads_are_refused_naming_the_file(tmp_path, trials, text, words):
    (tmp_path / GRF).write_bytes((trials / FALISSE / GRF).read_bytes())
    xml = tmp_path / "loads.xml"
    xml.write_text(text)
    with pytest.raises(InputError, match=re.escape(words)) as err:
        read_force_plates(xml)
    assert str(err.value.file) == str(xml)


def test_a_windows_datafile_path_is_found_beside_the_xml(tmp_path, trials):
    (tmp_path / GRF).write_bytes((trials / FALISSE / GRF).read_bytes())
    xml = tmp_path / "loads.xml"
    xml.write_text(_loads(datafile=f"C:\\Users\\someone\\GRF\\{GRF}"))
    assert _stance(read_force_plates(xml), "r") == _stance(
        read_force_plates(trials / FALISSE / XML), "r")


def test_every_shipped_trial_file_is_the_one_listed(trials):
    """Each data file is listed with its SHA-256 and matches it (the READMEs copied with the
    data are listed too; those written here are not)."""
    listed = re.findall(r"^([0-9a-f]{64})  (\S+)$", (trials / "README.md").read_text(), re.M)
    data = {str(p.relative_to(trials)) for p in trials.rglob("*")
            if p.is_file() and p.name != "README.md"}
    assert data <= {name for _, name in listed}  # two copies of one file: listed twice
    for digest, name in listed:
        assert hashlib.sha256((trials / name).read_bytes()).hexdigest() == digest, name
