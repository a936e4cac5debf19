"""A run streamed chunk by chunk gives what the run held in memory gives, in bounded memory:
the same tables, the same walk summary; the figures' window keeps only the latest seconds."""

import numpy as np
import pytest

import gaitsim

from gaitsim.analysis.gait import Strides, summary
from gaitsim.results.folder import TABLES, ResultsFolder, write_results
from gaitsim.simulate.result import Result
from gaitsim.results.window import Window


@pytest.fixture(scope="module")
def streamed(compiled, tmp_path_factory):
    walk = gaitsim.Walk()
    run, pattern = walk.runner(), walk.pattern
    folder = ResultsFolder(tmp_path_factory.mktemp("s") / "streamed")
    folder.start(compiled.model.biomod, run.parameters)
    strides, window, parts = Strides(), Window(2.0), []
    for chunk in run.chunks(6.0, progress=False):
        folder.add(chunk)
        strides.add(chunk)
        window.add(chunk)
        parts.append(chunk)
        assert len(window.parts) <= 6  # 2 s of 0.5 s chunks, and the one that crosses
    folder.finish(run.info())
    return run, folder.path, strides, window, Result.joined(parts, **run.info()), pattern


def test_streamed_tables_are_the_tables_of_the_whole_run(streamed, tmp_path, compiled):
    run, path, _, _, whole, _ = streamed
    assert run.status == "complete"
    again = write_results(whole, tmp_path / "whole", compiled.model.biomod)
    for name in (*TABLES, "coordinates.mot", "grf.mot", "model.bioMod"):
        assert (path / name).read_bytes() == (again / name).read_bytes(), name


def test_the_streamed_summary_is_the_summary_of_the_whole_run(streamed):
    run, _, strides, _, whole, pattern = streamed
    a, b = strides.summary(pattern, run.status), summary(whole, pattern)
    assert a["strides"] == b["strides"] >= 3
    for key in ("mean_speed_m_per_s", "heading_drift_deg", "lateral_drift_m",
                "stride_time_cv_after_two"):
        assert a[key] == pytest.approx(b[key], rel=1e-12, abs=1e-15), key
    np.testing.assert_allclose(a["stride_times_s"], b["stride_times_s"], rtol=1e-14)


def test_the_window_holds_the_last_seconds(streamed):
    _, _, _, window, whole, _ = streamed
    kept = window.result({})
    assert kept.t[-1] == whole.t[-1]
    assert 2.0 <= kept.t[-1] - kept.t[0] < 2.5
    np.testing.assert_array_equal(kept.q, whole.q[-len(kept.t):])
