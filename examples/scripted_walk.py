"""A scripted walk: the built-in average male scaled to 1.60 m and 55 kg walks 10 s on the
built-in gait pattern, its parameters scaled to the body; the summary is printed and the results
folder written."""

import gaitsim

walk = gaitsim.Walk(height=1.60, mass=55.0)
result = walk.run(10.0)
print(gaitsim.format_summary(result.summary()))
result.save("results/scripted_walk")
