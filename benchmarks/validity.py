"""Benchmark: how each shipped subject's own trial walks and matches its own plates.

For each trial of `src/gaitsim/data/trials/` with joint angles and per-foot plates: the pattern
fitted to it (`fit_trial`), walked on the average male scaled to the subject's height (its
legs' estimate where the trial states none) and mass, with the shipped foot and gains, for
--duration seconds without support, as `gaitsim walk --trial MOTION --grf FORCES --mass M`
does.  Per subject: whether it walks the whole duration or the time it falls, its lateral
drift, how high the fitted pattern holds the heel (its lower point) at the measured heel strike,
how far above the ground its swing foot passes and how long a foot is down (against the
plates), the vertical force's largest difference, RMSE and r per foot and the fore-aft RMSE
against its plates (`gaitsim validate`), and the right leg's joint moments' r
against the trial's inverse dynamics (`gaitsim inverse`).  The column "seen" says which of the
searches used the trial: only a trial that none has seen measures validity out of sample.
With --gains, the gains of another search: benchmarks/gains/ holds searches that left a subject
out (each file says how it was found), so that subject is walked on gains that never saw it.
--loso walks each subject on the search that left it out (LEFT_OUT; the shipped gains for
those no shipped search has seen).  --feedback F, with --feedforward, multiplies the sagittal
joints' driving gains (hip, knee and ankle flexion, kappa and nu) by F, so that the trial's own
torques carry more of the walk and the feedback less.

    python benchmarks/validity.py [--duration 20] [--foot heelpad] [--adapt] [--feedforward
        [--feedback F]] [--gains FILE | --loso] [--json FILE]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import gaitsim
from gaitsim.analysis.feedforward import trial_feedforward
from gaitsim.analysis.validation import VALIDATE_SKIP
from gaitsim.body.toes import DEFAULT_FOOT, FOOT_MODELS
from gaitsim.control.tuned import read_gains
from gaitsim.reports.inverse import inverse_dynamics
from gaitsim.reports.validation import NothingToCompare, validate_folder
from gaitsim.results.folder import ResultsFolder
from gaitsim.walk import FIGURES
from gaitsim.walking.gains import walk_parameters

TRIALS = Path(gaitsim.__file__).parent / "data" / "trials"
JOINTS = ("hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r")
SAGITTAL = ("hip_flexion", "knee_flexion", "ankle_dorsiflexion")  # the joints --feedback scales


@dataclass(frozen=True)
class Trial:
    name: str
    motion: Path
    grf: Path
    mass: float  # kg, as the trial states it
    height: float | None  # m, as the trial states it (None: estimated from its legs)
    seen: str  # which shipped search used it

    def seen_by(self, gains: Path | None) -> str:
        """Which searches used this trial: the shipped ones (gains None), or the pads' and the
        search of a tuned-gains file, from its settings (its --pattern and --patterns, each a
        pattern file whose provenance names the motion fitted; without --pattern a search walks
        the default pattern, subject01's)."""
        if gains is None:
            return self.seen
        default = self.motion.parent.name == "opensim_subject01_treadmill"
        settings = json.loads(gains.read_text())["method"]["settings"]
        nominal = settings.get("pattern", "")
        patterns = [nominal] * bool(nominal) + settings.get("patterns", [])
        files = [p.partition("@")[0].strip() for p in patterns]  # a shipped file's items say
        # more after the body; only the file counts here
        fitted = [_fitted_to(f, self.motion) for f in files]
        walked = (default and not nominal) or True in fitted
        used = [f"its pattern: {gains.name}'s tune"] if walked else []
        if None in fitted:
            used.append("perhaps: a pattern file of the search is not here to read")
        if default:
            used.append("its plates: the heelpad pads")
        return "; ".join(used) or "nothing"


def _fitted_to(pattern: str, motion: Path) -> bool | None:
    """Whether a pattern file was fitted to this motion (by its SHA-256); None: not readable."""
    try:
        provenance = json.loads(Path(pattern).read_text())["provenance"]
    except (OSError, ValueError, KeyError):
        return None
    return provenance["motion"]["sha256"] == hashlib.sha256(motion.read_bytes()).hexdigest()


SUBJECTS = (
    Trial("subject01 (treadmill)", TRIALS / "opensim_subject01_treadmill/subject01_walk1_ik.mot",
          TRIALS / "opensim_subject01_treadmill/subject01_walk1_grf_15s.mot", 72.6, 1.8034,
          "its plates: the heelpad pads and tune --grf-weight (stances before 7.5 s)"),
    Trial("subject11 (overground)",
          TRIALS / "opensim_rajagopal_subject11_overground/walk_ik_coordinates.mot",
          TRIALS / "opensim_rajagopal_subject11_overground/grf_walk.mot", 85.0, None,
          "its pattern: the shipped gains' tune --patterns"),
    Trial("Falisse subject1 (overground)",
          TRIALS / "falisse_subject1_overground/IK_gait_14_mtp.mot",
          TRIALS / "falisse_subject1_overground/External_Loads_gait_14_mtp.xml", 62.0, None,
          "nothing"),
    Trial("Uhlrich subject1 (treadmill)", TRIALS / "uhlrich_subject1_treadmill/results_ik.sto",
          TRIALS / "uhlrich_subject1_treadmill/External_Loads.xml", 86.0, None, "nothing"),
    Trial("Falisse subject1 at 1.43 m/s (overground)",
          TRIALS / "falisse_subject1_fast_overground/IK_gait_67.mot",
          TRIALS / "falisse_subject1_fast_overground/External_Loads_gait_67.xml", 62.0, None,
          "nothing"),
    Trial("OpenCap subject4 (overground)", TRIALS / "opencap_subject4_overground/walking4_ik.mot",
          TRIALS / "opencap_subject4_overground/External_Loads.xml", 62.6, None, "nothing"),
)


GAINS = Path(__file__).parent / "gains"
LEFT_OUT = {"subject01 (treadmill)": GAINS / "heelpad_without_subject01.json",
            "subject11 (overground)": GAINS / "heelpad_without_subject11.json"}


@dataclass(frozen=True)
class Variant:
    """How every trial is walked: the foot, the pattern adapted first (walk --adapt), the driving
    torques carrying the trial's inverse dynamics (walk --feedforward), the gains of a
    tuned-gains file (walk --gains; None: the foot's shipped gains), and the factor on the
    sagittal joints' driving gains (SAGITTAL; 1: as they are)."""

    foot: str = DEFAULT_FOOT
    adapt: bool = False
    feedforward: bool = False
    gains: Path | None = None
    feedback: float = 1.0

    def params(self):
        """The walk's parameters for the reference body (None: the foot's default walk)."""
        if self.gains is None and self.feedback == 1.0:
            return None
        params = walk_parameters(read_gains(self.gains)[0] if self.gains else None, self.foot)
        scaled = {name: replace(g, kappa=g.kappa * self.feedback, nu=g.nu * self.feedback)
                  for name, g in params.driving.gains.items() if name.startswith(SAGITTAL)}
        return replace(params, driving=params.driving.with_gains(**scaled))


def fitted_body(trial: Trial):
    """The trial's fitted pattern (fit_trial) and its height [m]: the trial's own, or its
    legs' estimate."""
    fitted = gaitsim.fit_trial(trial.motion, trial.grf)
    stature = fitted.pattern.provenance["stature"]
    if trial.height is None and stature is None:
        raise SystemExit(f"{trial.name}: no complete stance to estimate its height from")
    return fitted, trial.height or stature["height_m"]


def walked(trial: Trial, variant: Variant, duration: float, out: Path) -> dict:
    """One subject's figures, walked as ``variant`` says; its results folder and inverse
    dynamics under out."""
    fitted, height = fitted_body(trial)

    def walk_with(feedforward=None):
        return gaitsim.Walk(pattern=fitted.pattern, params=variant.params(), height=height,
                            mass=trial.mass, foot=variant.foot, adapt=variant.adapt,
                            feedforward=feedforward)
    walk = walk_with()
    if variant.feedforward:
        walk = walk_with(trial_feedforward(fitted, trial.motion, trial.grf, walk.subject))
    folder = ResultsFolder(out / "walk", FIGURES)
    run, summary = walk.run_to(folder, duration)
    ground = walk.pattern.provenance["ground"]
    strike = ground.get("at_measured_heel_strike_mm")  # the heel points' depths, as fit reports
    row = {"subject": trial.name, "seen": trial.seen_by(variant.gains), "height_m": height,
           "mass_kg": trial.mass,
           "status": run.status, "walked_s": folder.t_span[1] - folder.t_span[0],
           "lateral_drift_m": summary["lateral_drift_m"],
           "heel_height_at_measured_strike_mm": None if strike is None else
           -max(strike["heel_medial"], strike["heel_lateral"]),
           "swing_clearance_mm": ground.get("swing_clearance_mm"),
           "stance_percent": ground["stance_percent"],
           "measured_stance_percent": ground["measured_stance_percent"],
           "adaptation": walk.pattern.provenance.get("adaptation")}
    if run.status != "complete":
        return row
    try:
        feet = validate_folder(folder.path, trial.grf, trial.mass, VALIDATE_SKIP)["feet"]
    except NothingToCompare as err:
        return row | {"validation": str(err)}
    row["feet"] = {f: {"vertical_max_difference_percent": c["max_difference_percent_of_max"],
                       "vertical_rmse_percent_bw": c["rmse_percent_bw"],
                       "vertical_r": c["pearson_r"],
                       "fore_aft_rmse_percent_bw":
                           c["components"]["fore_aft"]["rmse_percent_bw"]}
                   for f, c in feet.items()}
    try:
        moments = inverse_dynamics(out / "inverse", trial.motion, trial.grf, trial.mass, height,
                                   duration=duration, walk=walk)
        row["moments_r"] = {j: moments["joints"][j]["pearson_r"] for j in JOINTS}
    except NothingToCompare as err:
        row["moments_r"] = str(err)
    return row


def _cell(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def table(rows: list[dict], duration: float) -> str:
    lines = ["| subject | seen by | walks | lateral drift m | heel above ground at measured "
             "strike mm | swing clearance mm | stance % "
             "(measured) | vertical max diff % R / L | RMSE % BW R / L | r R / L | fore-aft "
             "RMSE R / L | moments r hip / knee / ankle |", "|" + "---|" * 12]
    for r in rows:
        walks = (f"{duration:g} s" if r["status"] == "complete"
                 else f"{r['status']} at {r['walked_s']:.2f} s")
        feet, moments = r.get("feet"), r.get("moments_r")
        both = (lambda key, spec: " / ".join(_cell(feet[f][key], spec) for f in "rl")) \
            if feet else (lambda key, spec: "-")
        m = " / ".join(_cell(moments[j], ".2f") for j in JOINTS) \
            if isinstance(moments, dict) else "-"
        lines.append(
            f"| {r['subject']} | {r['seen']} | {walks} | {r['lateral_drift_m']:.2f} | "
            f"{_cell(r['heel_height_at_measured_strike_mm'], '.1f')} | "
            f"{_cell(r['swing_clearance_mm'], '.1f')} | {r['stance_percent']:.1f} "
            f"({_cell(r['measured_stance_percent'], '.1f')}) | "
            f"{both('vertical_max_difference_percent', '.1f')} | "
            f"{both('vertical_rmse_percent_bw', '.1f')} | {both('vertical_r', '.3f')} | "
            f"{both('fore_aft_rmse_percent_bw', '.1f')} | {m} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=20.0, help="each walk [s] (20)")
    parser.add_argument("--foot", choices=FOOT_MODELS, default=DEFAULT_FOOT)
    parser.add_argument("--adapt", action="store_true", help="adapt each pattern to the body "
                        "first, as walk --adapt does")
    parser.add_argument("--feedforward", action="store_true", help="the driving torques carry "
                        "each trial's inverse dynamics, as walk --feedforward does")
    parser.add_argument("--feedback", type=float, default=1.0, help="with --feedforward: the "
                        "hip, knee and ankle flexion's driving gains times this, in (0, 1] (1)")
    parser.add_argument("--gains", type=Path, help="a tuned-gains file of `gaitsim tune` "
                        "(default: the foot's shipped gains); the column seen says which "
                        "trials its search walked")
    parser.add_argument("--loso", action="store_true", help="each subject on the gains of the "
                        "search that left it out (leave one subject out)")
    parser.add_argument("--json", help="also write the rows as JSON here")
    args = parser.parse_args()
    if args.loso and args.gains:
        parser.error("--loso chooses the gains of each subject: give no --gains with it")
    if not 0.0 < args.feedback <= 1.0 or (args.feedback != 1.0 and not args.feedforward):
        parser.error("--feedback takes a factor in (0, 1], with --feedforward")
    variant = Variant(args.foot, args.adapt, args.feedforward, args.gains, args.feedback)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, trial in enumerate(SUBJECTS):
            chosen = replace(variant, gains=LEFT_OUT.get(trial.name)) if args.loso else variant
            rows.append(walked(trial, chosen, args.duration, Path(tmp) / str(i)))
            print(f"{trial.name}: {rows[-1]['status']}", flush=True)
    print(table(rows, args.duration))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
