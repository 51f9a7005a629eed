#!/usr/bin/env python3
"""Table of studies/rft_scaling.sh: dimensionless drawbar pull and sinkage of two wheels
scaled by Slonaker et al.'s relations, in the DEM and in RFT, on three packings each.

    python3 studies/rft_scaling.py OUT RESULTS

OUT holds the runs {a,b}_{dem,rft}/seed{1,2,3}; RESULTS is the JSON file to write. Also
writes OUT/results.md. Per model: each wheel's mean and sample standard deviation over the
packings of DP / W and z / R, and B's difference from A in units of the pooled spread.
"""

import json
import math
import os
import sys

COMMAND = "studies/rft_scaling.sh target/release/regolith"
# Load W [N] and rim radius R [m] of the two wheels (studies/rft_scaling.sh).
WHEELS = {"a": (19.6, 0.1), "b": (39.2, 0.2)}


def cases(out, name):
    """(seed, summary) of each run of one wheel and model."""
    for seed in (1, 2, 3):
        with open(os.path.join(out, name, f"seed{seed}", "summary.json")) as f:
            yield seed, json.load(f)


def stats(v):
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, s


def finite(v):
    """`v` with every NaN as None (JSON has no NaN)."""
    if isinstance(v, float) and math.isnan(v):
        return None
    if isinstance(v, (list, tuple)):
        return [finite(x) for x in v]
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    return v


def main():
    out, results = sys.argv[1], sys.argv[2]
    rows, summary = [], []
    for model in ("dem", "rft"):
        per = {}
        for wheel, (load, radius) in WHEELS.items():
            pull, sink = [], []
            for seed, c in cases(out, f"{wheel}_{model}"):
                p = float(c["mean_drawbar_pull"]) / load
                z = float(c["mean_sinkage"]) / radius
                pull.append(p)
                sink.append(z)
                rows.append([model, wheel.upper(), seed, p, z,
                             float(c["mean_slip"])])
            per[wheel] = (stats(pull), stats(sink))
        for k, name in ((0, "DP / W"), (1, "z / R")):
            (ma, sa), (mb, sb) = per["a"][k], per["b"][k]
            pooled = math.sqrt(0.5 * (sa * sa + sb * sb))
            summary.append([model, name, ma, sa, mb, sb, mb - ma,
                            (mb - ma) / pooled if pooled > 1e-9 * abs(ma) else float("nan")])
    data = {"command": COMMAND, "cases": rows, "summary": summary}
    with open(results, "w") as f:
        json.dump(finite(data), f, indent=1)
        f.write("\n")
    lines = ["| model | wheel | bed.seed | DP / W | z / R | slip |", "|---|---|---|---|---|---|"]
    lines += [f"| {m} | {w} | {s} | {p:.4f} | {z:.4f} | {sl:.3f} |" for m, w, s, p, z, sl in rows]
    lines += ["", "| model | figure | A mean | A sd | B mean | B sd | B - A | (B - A) / sd |",
              "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {m} | {n} | {a:.4f} | {sa:.4f} | {b:.4f} | {sb:.4f} | {d:+.4f} | {r:+.1f} |"
              for m, n, a, sa, b, sb, d, r in summary]
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
