"""Why the DEM pendulum's torque is about 3x the seed's measured 0.48 N m (issue: experiments,
section 4): the built-in `pendulum_experiment` at the four motor speeds, then one modelling
choice changed at a time at 0.818 rad/s (the built-in's contact law is Hertz; the first two
variants are the linear law it replaced, at E* t and at the line contact's secant stiffness). One `run_batch`, a table on stdout, JSON with --json.

    python examples/pendulum_gap.py [--workers 2] [--json gap.json]

Per case: peak torque [N m], its time after impact [ms], the largest contact force after
impact [N], and the torque peaks of the pass (rises above half the peak torque, counted with
hysteresis down to 30%).
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import regolith

SPEEDS = [0.409, 0.818, 1.636, 2.454]

# Johnson (1985) sec. 5.6 / Puttock & Thwaite (1969): two 14 mm disks of a 4.76 mm, E = 3.6 MPa,
# nu = 0.5 sheet pressed together behave as a line contact with a logarithmic compliance; its
# secant stiffness is 4.1e3 N/m at 1 N and 5.0e3 N/m at 3.5 N (see the issue note), against
# the linear default K_n = E* t = 11,424 N/m.
LINE_CONTACT_KN = 4.5e3

CASES: list[tuple[str, dict[str, object]]] = [
    (f"omega={w}", {"pendulum.omega": w}) for w in SPEEDS
] + [
    ("linear law, K_n = E* t", {"material.model": "linear"}),
    ("linear, line-contact K_n", {"material.model": "linear", "material.kn": LINE_CONTACT_KN,
                                  "material.kt": LINE_CONTACT_KN * 2 / 3}),
    ("grain friction 0.4", {"material.friction": 0.4}),
    ("grain friction 1.0", {"material.friction": 1.0}),
    ("bar friction 0.2", {"material.body_friction": 0.2}),
    ("bar friction 0.8", {"material.body_friction": 0.8}),
    ("wall friction 0.2", {"walls.friction": 0.2}),
    ("wall friction 0.8", {"walls.friction": 0.8}),
    ("box play 7 mm", {"bed.length": 0.574}),
    ("box play 14 mm", {"bed.length": 0.581}),
    ("reach 24 mm", {"pendulum.pivot_height": 0.136}),
    ("reach 32 mm", {"pendulum.pivot_height": 0.128}),
    ("restitution 0.3", {"material.restitution": 0.3}),
    ("restitution 0.9", {"material.restitution": 0.9}),
]

OBSERVE = ["t", "torque", "contacts", "max_contact_force"]


def peaks(torque: np.ndarray, peak: float) -> int:
    """Rises above half the peak, each ended by a fall below 30% of it."""
    count, up = 0, False
    for v in np.abs(torque):
        if not up and v > 0.5 * peak:
            count, up = count + 1, True
        elif up and v < 0.3 * peak:
            up = False
    return count


def metrics(series: np.ndarray) -> dict[str, float]:
    t, torque, contacts, fmax = (series[k] for k in range(4))
    ok = ~np.isnan(t)
    t, torque, contacts, fmax = t[ok], torque[ok], contacts[ok], fmax[ok]
    touching = np.nonzero(contacts > 0)[0]
    if len(t) == 0:  # the case failed
        return {"peak_torque": float("nan"), "peak_after_impact_ms": float("nan"),
                "max_contact_force": float("nan"), "peaks": -1}
    if len(touching) == 0:
        return {"peak_torque": 0.0, "peak_after_impact_ms": float("nan"),
                "max_contact_force": float("nan"), "peaks": 0}
    i0 = touching[0]
    k = i0 + int(np.argmax(np.abs(torque[i0:])))
    peak = float(abs(torque[k]))
    return {
        "peak_torque": peak,
        "peak_after_impact_ms": 1e3 * float(t[k] - t[i0]),
        "max_contact_force": float(np.max(fmax[i0:])),
        "peaks": peaks(torque[i0:], peak),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--json", default=None)
    p.add_argument("--only", default=None, help="run only cases whose label contains this")
    a = p.parse_args()
    cases = [c for c in CASES if a.only is None or a.only in c[0]]
    base = regolith.Scenario.builtin("pendulum_experiment")
    names = sorted({k for _, o in cases for k in o})
    defaults = {k: _value(base, k) for k in names}
    params = [[o.get(k, defaults[k]) for k in names] for _, o in cases]
    out = regolith.run_batch(base, params, names, OBSERVE, workers=a.workers, errors="nan")
    rows = []
    print(f"{'case':26s} {'peak [N m]':>10s} {'after impact [ms]':>18s} {'max force [N]':>14s} {'peaks':>6s}")
    for (label, _), series in zip(cases, out):
        m = metrics(series)
        rows.append({"case": label, **m})
        print(f"{label:26s} {m['peak_torque']:10.3f} {m['peak_after_impact_ms']:18.1f} "
              f"{m['max_contact_force']:14.2f} {m['peaks']:6d}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


def _value(sc: regolith.Scenario, key: str) -> object:
    """The resolved value of `key` in `sc` (read back from its TOML)."""
    import tomllib

    table = tomllib.loads(sc.to_toml())
    for part in key.split("."):
        table = table[part]
    return table


if __name__ == "__main__":
    main()
