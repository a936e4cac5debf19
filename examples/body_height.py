"""Body size against force plates: the default pattern walked 20 s on the built-in subject
scaled to five heights at subject01's mass (72.6 kg), each walk's stances compared with
subject01's plates.  The same joint angles on longer legs make longer steps at the same cadence,
so a taller body walks faster and its vertical force swings more (docs/walking.md, "Against
measured force plates").  Prints a line per body, with both feet's vertical force at the step
frequency and twice it (analysis/harmonics.py), and writes body_height.png: the right foot's
mean vertical force over the stance beside the plates', and speed and RMSE against height."""

import matplotlib.pyplot as plt

import gaitsim
from gaitsim.analysis import harmonics
from gaitsim.analysis.validation import DEFAULT_MASS, DEFAULT_PLATES, VALIDATE_SKIP
from gaitsim.common.physics import GRAVITY

HEIGHTS = (1.70, 1.75, 1.803, 1.85, 1.90)  # m: 1.75 is the built-in subject's, 1.803 subject01's


def validated(height: float, plates) -> dict:
    """A 20 s walk on the body of this height, and its figures against the plates."""
    walk = gaitsim.Walk(height=height, mass=DEFAULT_MASS)
    result = walk.run(20.0)
    forces = {f: result.grf[:, i, :] for i, f in enumerate("rl")}
    figures = gaitsim.against_plates(result.t, forces, plates, walk.weight,
                                     DEFAULT_MASS * GRAVITY, VALIDATE_SKIP)
    steps = harmonics.compared(result.t, {f: forces[f][:, 2] for f in "rl"}, plates,
                               walk.weight, DEFAULT_MASS * GRAVITY, VALIDATE_SKIP)
    return {"status": result.status, "speed": result.summary()["mean_speed_m_per_s"],
            "steps": steps, **figures}


def main():
    plates = gaitsim.read_force_plates(DEFAULT_PLATES)
    runs = {}
    for height in HEIGHTS:
        run = runs[height] = validated(height, plates)
        rmse = " / ".join(f"{run[f]['rmse_percent_bw']:.2f}" for f in "rl")
        peak = run["r"]["peaks"]["simulated"]["loading"]["value_bw"]
        sim, meas = run["steps"]["simulated_bw"], run["steps"]["measured_bw"]
        print(f"{height:.3f} m: {run['status']}, {run['speed']:.3f} m/s, vertical RMSE {rmse} "
              f"% BW (right / left), loading peak {peak:.3f} BW, at the step frequency "
              f"{sim[0]:.3f} and twice it {sim[1]:.3f} BW (plates {meas[0]:.3f}, {meas[1]:.3f})",
              flush=True)

    fig, (curves, trend) = plt.subplots(1, 2, figsize=(11, 4.2))
    stance = [100 * i / (len(runs[HEIGHTS[0]]["r"]["measured_mean_bw"]) - 1)
              for i in range(len(runs[HEIGHTS[0]]["r"]["measured_mean_bw"]))]
    for height, run in runs.items():
        curves.plot(stance, run["r"]["simulated_mean_bw"], lw=1.2, label=f"{height:.3f} m")
    curves.plot(stance, runs[HEIGHTS[0]]["r"]["measured_mean_bw"], "k--", lw=2,
                label="subject01's plates")
    curves.set(xlabel="right foot's stance [%]", ylabel="vertical force [body weights]",
               title="Mean vertical force over the stance")
    curves.legend(fontsize=8)
    trend.plot(HEIGHTS, [runs[h]["r"]["rmse_percent_bw"] for h in HEIGHTS], "o-", label="right")
    trend.plot(HEIGHTS, [runs[h]["l"]["rmse_percent_bw"] for h in HEIGHTS], "s-", label="left")
    trend.set(xlabel="body height [m]", ylabel="vertical RMSE [% body weight]",
              title="Against subject01's plates")
    trend.axvline(1.803, color="grey", lw=0.8, ls=":")
    trend.legend(loc="upper left", fontsize=8)
    speed = trend.twinx()
    speed.plot(HEIGHTS, [runs[h]["speed"] for h in HEIGHTS], "^:", color="tab:green")
    speed.set_ylabel("speed [m/s] (triangles)", color="tab:green")
    fig.tight_layout()
    fig.savefig("body_height.png", dpi=120)
    print("wrote body_height.png")


if __name__ == "__main__":
    main()
