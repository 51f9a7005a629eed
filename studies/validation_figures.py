#!/usr/bin/env python3
"""Reruns the figures of docs/src/validation.md into studies/results/validation.json.

    python3 studies/validation_figures.py [--only PART,...] [--regolith BIN] [--work DIR]

PARTS: stable_dt (regolith validate stable_dt), energy (the energy budget of four shortened
built-ins), projectile (the Tanaka projectile and its variants), photoelastic (the solver on
the rendered lattice sets: studies/photoelastic_accuracy.sh), calibration (read from the
committed reports of studies/calibrate_bed/result/, which `regolith calibrate` writes),
wheel_sweeps (studies/lug_length.toml and traction_load.toml: eleven runs of the full wheel,
the longest part). With --only, the other parts'
figures already in the results file are kept. Needs only python3 and the regolith binary
(default: `regolith` on the PATH). On two cores shared with other work the whole took about
20 minutes, 15 of them wheel_sweeps.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results", "validation.json")
COMMAND = "python3 studies/validation_figures.py"


def run(args, cwd):
    """Runs a command, failing loudly with its output."""
    p = subprocess.run(args, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p.stdout


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def stable_dt(reg, work):
    """The divergence step of the stable_dt checks over their estimate, as printed."""
    out = {}
    for line in run([reg, "validate", "stable_dt"], work).splitlines():
        w = line.split()
        if len(w) > 5 and w[0].startswith("stable_dt_"):
            out[w[0]] = dict(zip(["expected", "measured", "error", "tolerance"],
                                 map(float, w[1:5])))
    return out


ENERGY_CASES = [
    ("bed", ["settle_time=0.1"]),
    ("pendulum", ["duration=0.1"]),
    ("wheel", ["settle_time=0.05", "duration=0.1"]),
    ("projectile", ["duration=0.02"]),
]


def energy(reg, work):
    """The energy budget's residual, in per cent of the budget, on shortened built-ins."""
    out = {}
    for name, short in ENERGY_CASES:
        d = os.path.join(work, f"energy_{name}")
        sets = [a for s in short + ['output.observers=["energy"]'] for a in ("--set", s)]
        run([reg, "run", name, "-q", "--out", d, *sets], work)
        out[name] = {
            "sets": short,
            "residual_percent": 100 * summary(d)["energy_residual_relative"],
        }
    return out


PROJECTILE_VARIANTS = [
    ("builtin", []),
    ("restitution_0.1", ["material.restitution=0.1", "dt=3e-7"]),
    ("disk_mass", ["projectile.thickness=0.004"]),
    ("one_row", ["bed.rows=1"]),
    ("twenty_rows", ["bed.rows=20"]),
    ("between_columns", ["projectile.x=0.147"]),
    ("ten_times_heavier", ["projectile.density=78500"]),
    ("at_20_m_s", ["projectile.speed=20"]),
    ("poured", ['bed.packing="random"', "bed.rows=14", "bed.radius_min=0.0025",
                "settle_time=0.3", "bed.play=0"]),
    ("poured_bidisperse", ['bed.packing="random"', "bed.rows=14", "bed.radius_min=0.0025",
                           "settle_time=0.3", "bed.play=0", "bed.bidisperse=true"]),
]


def last_vy(run_dir):
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["vy"])


def projectile(reg, work):
    """Upward speed at the end [m/s] and deepest penetration [mm] of each variant."""
    out = {}
    for name, sets in PROJECTILE_VARIANTS:
        d = os.path.join(work, f"projectile_{name}")
        args = [a for s in sets for a in ("--set", s)]
        run([reg, "run", "projectile", "-q", "--out", d, *args], work)
        s = summary(d)
        out[name] = {
            "sets": sets,
            "vy_end": last_vy(d),
            "max_penetration_mm": 1000 * s["max_penetration"],
            "grains": s["grains"],
        }
    # The page's table: the variant's `--set`s, the vertical speed at the end, the deepest.
    table = [[" ".join(f"`{x}`" for x in sets) or "the built-in", v["vy_end"],
              v["max_penetration_mm"]] for (_, sets), v in zip(PROJECTILE_VARIANTS, out.values())]
    return {"variants": out, "table": table}


def photoelastic(reg, work):
    """The lattice sets of studies/photoelastic_accuracy.sh, one row per radius and noise."""
    env = dict(os.environ, REGOLITH=reg, RESULTS_JSON=os.path.join(work, "pe_rows.json"))
    if os.path.exists(env["RESULTS_JSON"]):
        os.remove(env["RESULTS_JSON"])
    subprocess.run(["bash", os.path.join(HERE, "photoelastic_accuracy.sh"),
                    os.path.join(work, "pe_accuracy"), "40", "50", "75"],
                   env=env, check=True, stdout=subprocess.DEVNULL)
    with open(env["RESULTS_JSON"]) as f:
        return {"lattice": json.load(f)}


# The seed's wheel studies: (study, the varied key); the cases share one settled bed.
WHEEL_STUDIES = [("lug_length", "wheel.lug_length"), ("traction_load", "control.traction_load")]


def wheel_sweeps(reg, work):
    """The summary of each case of the wheel studies, and the page's tables from it: the
    performance figures [mm, N, N m] and the sinkage measures [mm] with the lugs' share."""
    out = {}
    for study, key in WHEEL_STUDIES:
        d = os.path.join(work, study)
        shutil.rmtree(d, ignore_errors=True)  # a sweep resumes finished cases: start afresh
        run([reg, "sweep", os.path.join(HERE, f"{study}.toml"), "--jobs", "2", "--out", d,
             "--quiet"], work)
        with open(os.path.join(d, "summary.csv")) as f:
            # Numbers as numbers; an empty cell (a figure the run could not give) as NaN.
            rows = [{k: float(v or "nan") if re.fullmatch(r"[-+0-9.eE]*|nan|NaN", v) else v
                     for k, v in r.items()} for r in csv.DictReader(f)]
        mm = 1000.0
        out[study] = {
            "cases": rows,
            "performance": [[r[key], r["mean_slip"], mm * r["mean_sinkage"],
                             r["mean_gross_traction"], r["mean_drawbar_pull"], r["mean_torque"],
                             r["tractive_efficiency"], r["distance"]] for r in rows],
            "sinkage": [[r[key], r["mean_slip"], mm * r["mean_sinkage"],
                         mm * r["mean_lug_sinkage"], mm * r["mean_drive_sinkage"],
                         mm * r["rut_depth"] if math.isfinite(r["rut_depth"]) else "not cleared",
                         r["mean_lug_traction"] / r["mean_gross_traction"]]
                        for r in rows],
        }
    return out


CALIBRATE_BED_TRUTH = {"material.friction": 0.422, "material.kn": 7256.0}


def calibration_report(path):
    """The best candidate, its loss and the profile rises of a committed `report.txt`."""
    with open(path) as f:
        text = f.read()
    best = re.search(r"best loss (\S+) \(seed-to-seed standard error (\S+)\)", text)
    out = {"loss": float(best.group(1)), "loss_se": float(best.group(2)),
           "runs": int(re.search(r"runs (\d+) of the budget", text).group(1))}
    for key, truth in CALIBRATE_BED_TRUTH.items():
        value = float(re.search(rf"^  {re.escape(key)} = (\S+)$", text, re.M).group(1))
        rise = re.search(rf"{re.escape(key)}: (.*?): the profile rises (\S+) > 3 x (\S+)", text)
        out[key.split(".")[1]] = {"value": value, "error_percent": 100 * (value / truth - 1),
                                  "verdict": rise.group(1), "profile_rise": float(rise.group(2)),
                                  "three_se": 3 * float(rise.group(3))}
    return out


def calibration(reg, work):
    """Reads the committed reports of the poured-bed twin experiment (no run: `regolith
    calibrate studies/calibrate_bed.toml --jobs 2`, 135 runs, writes them)."""
    d = os.path.join(HERE, "calibrate_bed", "result")
    return {"same_packings": calibration_report(os.path.join(d, "report.txt")),
            "other_packings": calibration_report(os.path.join(d, "other_packings", "report.txt"))}


PARTS = {"stable_dt": stable_dt, "energy": energy, "projectile": projectile,
         "photoelastic": photoelastic, "calibration": calibration, "wheel_sweeps": wheel_sweeps}


def no_nan(v):
    """JSON has no NaN: a figure a run could not give (NaN) is written as null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: no_nan(x) for k, x in v.items()}
    if isinstance(v, list):
        return [no_nan(x) for x in v]
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default=",".join(PARTS))
    ap.add_argument("--regolith", default="regolith")
    ap.add_argument("--work", default="runs/validation_figures")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)
    reg = a.regolith if "/" not in a.regolith else os.path.abspath(a.regolith)
    old = {}
    if os.path.exists(RESULTS):
        with open(RESULTS) as f:
            old = json.load(f)
    new = dict(old, command=COMMAND)
    for part in a.only.split(","):
        if part not in PARTS:
            sys.exit(f"--only {part}: allowed {', '.join(PARTS)}")
        print(f"{part} ...", file=sys.stderr)
        new[part] = PARTS[part](reg, work)
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as f:
        json.dump(no_nan(new), f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"wrote {os.path.relpath(RESULTS, os.path.dirname(HERE))}")


if __name__ == "__main__":
    main()
