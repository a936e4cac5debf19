"""A walk on one's own trial: a gait pattern fitted to a measured OpenSim trial (here the
overground walk of Rajagopal et al. 2016 shipped with gaitsim; use your own .mot and GRF
files), saved, and walked by the model for 5 s.  The default gains were tuned on the built-in
pattern: on this trial's pattern the walk falls within two seconds, and the summary says when
(issue 14 is about walking on any subject's trial)."""

from pathlib import Path

import gaitsim

TRIAL = Path(gaitsim.__file__).parent / "data" / "trials" / "opensim_rajagopal_subject11_overground"

trial = gaitsim.fit_trial(TRIAL / "walk_ik_coordinates.mot", TRIAL / "grf_walk.mot")
print(f"stride {trial.pattern.period:.3f} s, {trial.pattern.harmonics} harmonics")
Path("results").mkdir(exist_ok=True)
trial.pattern.to_json("results/own_pattern.json")
walk = gaitsim.Walk(pattern=trial.pattern)
result = walk.run(5.0)
print(gaitsim.format_summary(result.summary()))
result.save("results/own_trial")
