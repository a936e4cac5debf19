"""`gaitsim sensitivity`: the table, the tornado charts and every run, in an output folder;
runs on local processes or on a dask cluster (--scheduler), resumable."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

from gaitsim.analysis.effects import EFFECTS
from gaitsim.cli import options
from gaitsim.common.atomic import write_png, write_text
from gaitsim.common.errors import InputError
from gaitsim.common.outputs import check_folder
from gaitsim.sensitivity import GROUPS, PARAMETERS, SensitivitySettings, run_case, select, table, \
    tasks
from gaitsim.sweep import Sweep, open_folder
from gaitsim.viz.sensitivity import csv_text, markdown, tornado

TABLES = ("sensitivity.json", "sensitivity.csv", "sensitivity.md")
CHARTS = tuple(f"tornado_{e}.png" for e in EFFECTS)


def add_parser(sub) -> None:
    s = sub.add_parser("sensitivity", help="the paper's sensitivity study: every parameter "
                       "changed one at a time, effects tabled and charted")
    s.add_argument("--subject", help="subject TOML (default: the average male)")
    options.add_body(s)
    s.add_argument("--pattern", help="gait pattern JSON (default: the shipped one)")
    d = SensitivitySettings()
    s.add_argument("--fraction", type=float, default=d.fraction,
                   help=f"relative change down and up, in (0, 1) ({d.fraction:g})")
    s.add_argument("--duration", type=float, default=d.duration,
                   help=f"each walk [s] ({d.duration:g})")
    s.add_argument("--parameters", help=f"comma-separated names or groups ({', '.join(GROUPS)}); "
                   "default: all")
    s.add_argument("--list", action="store_true", help="print every parameter and exit")
    s.add_argument("--scheduler", help="a dask.distributed scheduler's address "
                   "(tcp://host:8786); default: local processes")
    s.add_argument("--workers", type=int, help="local processes (default: one per core)")
    s.add_argument("--out", default="results/sensitivity", help="output folder; a folder of "
                   "the same sweep is resumed")
    s.set_defaults(func=command)


def command(args) -> int:
    if args.list:
        print("\n".join(f"{n}  ({g})" for n, g in PARAMETERS.items()))
        return 0
    names = select(args.parameters)
    settings = SensitivitySettings(fraction=args.fraction, duration=options.duration(
        args.duration))
    if args.workers is not None and not 1 <= args.workers <= 1024:
        raise InputError(f"must be a number of processes from 1 to 1024, got {args.workers}",
                         where="--workers")
    if args.pattern is not None and not Path(args.pattern).is_file():
        raise InputError("no such file", file=args.pattern, where="--pattern")
    walk = {"subject": asdict(options.subject(args)),
            "pattern": None if args.pattern is None else str(Path(args.pattern).resolve())}
    out = check_folder(Path(args.out), "--out")
    sweep = Sweep(run_case, args.scheduler, args.workers)  # a silent scheduler: exit 2 here
    try:
        todo = tasks(walk, names, settings)
        sweep.folder = open_folder(out, {"kind": "sensitivity", "tasks": todo},
                                   TABLES + CHARTS, "--out")
        runs = sweep.map(todo)
    finally:
        sweep.close()
    found = table(runs, names, walk, settings.fraction)
    write_text(out / TABLES[0], json.dumps(found, indent=1, sort_keys=True) + "\n")
    write_text(out / TABLES[1], csv_text(found, EFFECTS))
    write_text(out / TABLES[2], markdown(found, EFFECTS))
    for effect, chart in zip(EFFECTS, CHARTS):
        unit, description = EFFECTS[effect]
        figure = tornado(found, effect, unit, description)
        if figure is not None:
            write_png(figure, out / chart)
    print(f"wrote {out}: {', '.join(TABLES)} and the tornado charts; {len(sweep.ran)} runs now, "
          f"{len(runs) - len(sweep.ran)} taken from earlier")
    return 0
