#!/usr/bin/env python3
"""Why the photoelastic solver's failed disks failed, from their ground truth.

    studies/photoelastic_failures.py SOLVED_DIR [--density 1200] [--thickness 0.00476]

SOLVED_DIR is a `regolith photoelastic solve` output of rendered frames (its truth.csv; the
images' JSON sidecars, named in its image column, relative to SOLVED_DIR's parent, as
studies/photoelastic_accuracy.sh leaves them). Each whole disk judged (edge 0) is classed:

- dim: its mean contact force is below 5% of the mean over its picture's judged disks (a
  fringe order of about 0.01 at fsigma 60: a fraction of one grey level);
- out of balance: its contact forces and its weight (density x pi r^2 x thickness x g; the
  defaults are the impact built-in's nylon disks) leave a net force above 25% of its mean
  contact force: it is accelerating, and no force-balanced fit can give its forces;
- faint: its fringes are fainter than the picture's noise: the spread of its fitted pixels
  (particles.csv) less the noise (summary.json), sqrt(spread^2 - noise^2), below the noise;
- other: what the solver itself got wrong.

Prints the counts of each class among the disks judged and among those failed (worst contact
off by more than 25% of the disk's mean force, or left unsolved).
"""
import argparse
import csv
import json
import math
import os
import sys


def classify(disk, packing_mean, density, thickness, spread, noise):
    contacts = disk["contacts"]
    mean = sum(c["force"] for c in contacts) / len(contacts)
    if mean < 0.05 * packing_mean:
        return "dim"
    fx = fy = 0.0
    for c in contacts:
        b, n, t = c["beta"], c["normal_force"], c["tangential_force"]
        fx += -n * math.cos(b) - t * math.sin(b)
        fy += -n * math.sin(b) + t * math.cos(b)
    weight = density * math.pi * disk["r"] ** 2 * thickness * 9.81
    if math.hypot(fx, fy - weight) > 0.25 * mean:
        return "out of balance"
    if spread is not None and math.sqrt(max(0.0, spread**2 - noise**2)) < noise:
        return "faint"
    return "other"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("solved_dir")
    ap.add_argument("--density", type=float, default=1200.0, help="grain density [kg/m^3]")
    ap.add_argument("--thickness", type=float, default=0.00476, help="disk thickness [m]")
    a = ap.parse_args()
    truth_csv = os.path.join(a.solved_dir, "truth.csv")
    if not os.path.isfile(truth_csv):
        sys.exit(f"{truth_csv}: not found (solve rendered frames, with their JSON sidecars)")
    base = os.path.dirname(os.path.abspath(a.solved_dir))
    rows = [r for r in csv.DictReader(open(truth_csv)) if r["edge"] == "0"]
    frames = {}
    for r in rows:
        path = os.path.join(base, os.path.splitext(r["image"])[0] + ".json")
        if path not in frames:
            frames[path] = {d["id"]: d for d in json.load(open(path))["disks"]}
    # Each disk's fitted pixels' spread, and each frame's noise.
    noise = json.load(open(os.path.join(a.solved_dir, "summary.json"))).get("noise", [])
    spreads = {}
    for p in csv.DictReader(open(os.path.join(a.solved_dir, "particles.csv"))):
        if p.get("spread"):
            spreads[(p["image"], p["id"])] = (float(p["spread"]), noise[int(p["frame"])])
    judged = {"dim": 0, "out of balance": 0, "faint": 0, "other": 0}
    failed = dict(judged)
    by_image = {}
    for r in rows:
        by_image.setdefault(r["image"], []).append(r)
    for image, image_rows in by_image.items():
        disks = frames[os.path.join(base, os.path.splitext(image)[0] + ".json")]
        chosen = [disks[int(r["id"])] for r in image_rows]
        means = [sum(c["force"] for c in d["contacts"]) / len(d["contacts"]) for d in chosen]
        packing = sum(means) / len(means)
        for r, d in zip(image_rows, chosen):
            spread, level = spreads.get((image, r["id"]), (None, 0.0))
            kind = classify(d, packing, a.density, a.thickness, spread, level)
            judged[kind] += 1
            if float(r["worst_error"]) > 0.25:
                failed[kind] += 1
    print("| class | judged | failed |")
    print("|---|---|---|")
    for kind in judged:
        print(f"| {kind} | {judged[kind]} | {failed[kind]} |")
    print(f"| all | {sum(judged.values())} | {sum(failed.values())} |")


if __name__ == "__main__":
    main()
