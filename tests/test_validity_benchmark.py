"""benchmarks/validity.py's column "seen by" read from a tuned-gains file's settings: the
shipped files describe their pattern items in words after the body, and a search's own file
names its pattern files."""

from pathlib import Path

import gaitsim
from conftest import benchmark

SHIPPED = Path(gaitsim.__file__).parent / "data" / "tuned_walk_heelpad.json"


def test_the_shipped_gains_file_is_read_for_which_trials_it_saw():
    validity = benchmark("validity")
    subject01, subject11, falisse, *_ = validity.SUBJECTS
    perhaps = "perhaps: a pattern file of the search is not here to read"  # subject11.json
    assert subject01.seen_by(SHIPPED) == (f"its pattern: tuned_walk_heelpad.json's tune; "
                                          f"{perhaps}; its plates: the heelpad pads")
    assert falisse.seen_by(SHIPPED) == perhaps


def test_a_search_that_left_subject01_out_saw_subject11s_pattern():
    validity = benchmark("validity")
    subject01, subject11, falisse, *_ = validity.SUBJECTS
    left_out = validity.LEFT_OUT["subject01 (treadmill)"]
    assert subject11.seen_by(left_out).startswith("its pattern: heelpad_without_subject01.json")
    assert falisse.seen_by(left_out) == "nothing"
    assert "its pattern" not in subject01.seen_by(left_out)


def test_feedback_scales_the_sagittal_driving_gains_alone():
    """--feedback F multiplies the hip, knee and ankle flexion's kappa and nu by F, every other
    parameter of the foot's default walk kept; without it the variant keeps the default walk."""
    validity = benchmark("validity")
    assert validity.Variant().params() is None
    default = validity.walk_parameters(foot=validity.DEFAULT_FOOT)
    scaled = validity.Variant(feedforward=True, feedback=0.3).params()
    for name, gains in default.driving.gains.items():
        factor = 0.3 if name.startswith(validity.SAGITTAL) else 1.0
        assert scaled.driving.gains[name].kappa == gains.kappa * factor
        assert scaled.driving.gains[name].nu == gains.nu * factor
    assert sum(name.startswith(validity.SAGITTAL) for name in default.driving.gains) == 6
    assert validity.replace(scaled, driving=default.driving) == default
