"""A walk on one's own trial: a gait pattern fitted to a measured OpenSim trial (here the
overground walk of Rajagopal et al. 2016 shipped with gaitsim; use your own .mot and GRF
files), saved, and walked for 10 s by the model scaled to the subject's body: the height its
legs imply (the fit's estimate) and its 85 kg.  `gaitsim walk --trial` does the same from the
command line, and validates against the plates too."""

from pathlib import Path

import gaitsim

TRIAL = Path(gaitsim.__file__).parent / "data" / "trials" / "opensim_rajagopal_subject11_overground"

trial = gaitsim.fit_trial(TRIAL / "walk_ik_coordinates.mot", TRIAL / "grf_walk.mot")
height = trial.pattern.provenance["stature"]["height_m"]
print(f"stride {trial.pattern.period:.3f} s, {trial.pattern.harmonics} harmonics, "
      f"height from the legs {height:.3f} m")
Path("results").mkdir(exist_ok=True)
trial.pattern.to_json("results/own_pattern.json")
walk = gaitsim.Walk(pattern=trial.pattern, height=height, mass=85.0)
result = walk.run(10.0)
print(gaitsim.format_summary(result.summary()))
result.save("results/own_trial")
