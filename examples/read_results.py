"""Reading a results folder with pandas: a 3 s walk written to disk, then its ground reaction
forces read back and each foot's largest vertical force printed in body weights."""

import json

import pandas as pd

import gaitsim

walk = gaitsim.Walk()
walk.run_to("results/read_results", 3.0)
grf = pd.read_csv("results/read_results/grf.csv")
summary = json.load(open("results/read_results/summary.json"))
print(f"status {summary['status']}, {len(grf)} samples")
for foot in ("r", "l"):
    print(f"{foot} foot: peak vertical force {grf[f'{foot}_Fz'].max() / walk.weight:.2f} BW")
