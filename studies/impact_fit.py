"""Fits the impact studies' summary.csv files (studies/impact_speed.toml, impact_scaling.toml).

    python3 studies/impact_fit.py sweeps/impact_speed sweeps/impact_scaling

Drag: F = f0 + c v^alpha over (drag_speed, drag_force) of every case, alpha by a grid search
with (f0 >= 0, c) by linear least squares at each alpha; then the Poncelet fit F = f0 + h v^2 and h
over rho_A D (rho_A: the settled bed's areal mass density, D: the intruder's diameter).
Peak force: log-log slopes of peak_force (and peak_time) against each quantity varied alone.
Needs numpy only.
"""
import csv
import math
import sys
import tomllib
from pathlib import Path

import numpy as np


def rows(sweep):
    with open(Path(sweep) / "summary.csv") as f:
        return list(csv.DictReader(f))


def scenario(sweep, case):
    with open(Path(sweep) / "cases" / case / "scenario.toml", "rb") as f:
        return tomllib.load(f)


def areal_density(sc, grains, surface):
    """Mass per unit bed area [kg/m^2]: disks' mass over the settled box's width x height."""
    bed, mat = sc["bed"], sc["material"]
    r1, r2 = bed["radius_min"], bed["radius"]
    width = 2 * r2 * bed["columns"] + bed["play"]
    mean_area = math.pi * (r1 * r1 + r2 * r2) / 2
    return grains * mean_area * sc["thickness"] * mat["density"] / (width * surface)


def power_fit(v, F):
    best = None
    for a in np.arange(0.5, 4.0001, 0.01):
        A = np.column_stack([np.ones_like(v), v**a])
        coef, *_ = np.linalg.lstsq(A, F, rcond=None)
        if coef[0] < 0:  # a negative quasi-static force is unphysical: f0 = 0
            coef = np.array([0.0, float(v**a @ F / (v**a @ v**a))])
        res = float(np.sum((A @ coef - F) ** 2))
        if best is None or res < best[0]:
            best = (res, a, coef)
    return best[1], best[2]


def slope(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = (x > 0) & (y > 0)
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0]) if ok.sum() > 1 else float("nan")


def drag(sweep):
    rs = [r for r in rows(sweep) if r["drag_force"] not in ("", "nan", "NaN")]
    v = np.array([float(r["drag_speed"]) for r in rs])
    F = np.array([float(r["drag_force"]) for r in rs])
    alpha, (f0, c) = power_fit(v, F)
    A = np.column_stack([np.ones_like(v), v**2])
    (g0, h), *_ = np.linalg.lstsq(A, F, rcond=None)
    r2 = 1 - np.sum((A @ [g0, h] - F) ** 2) / np.sum((F - F.mean()) ** 2)
    sc = scenario(sweep, rs[0]["case"])
    rho_a = areal_density(sc, float(rs[0]["grains"]), float(rs[0]["surface"]))
    D = 2 * sc["projectile"]["radius"]
    print(f"drag: {len(rs)} cases, v = {v.min():.2f}-{v.max():.2f} m/s")
    print(f"  F = f0 + c v^alpha: alpha = {alpha:.2f}, f0 = {f0:.3f} N, c = {c:.3f}")
    print(f"  Poncelet F = f0 + h v^2: f0 = {g0:.3f} N, h = {h:.4f} kg/m, R^2 = {r2:.3f}")
    print(f"  rho_A = {rho_a:.3f} kg/m^2, h / (rho_A D) = {h / (rho_a * D):.3f}")
    speeds = sorted({float(r["projectile.speed"]) for r in rows(sweep)})
    peak = [np.mean([float(r["peak_force"]) for r in rows(sweep)
                     if float(r["projectile.speed"]) == s]) for s in speeds]
    tpk = [np.mean([float(r["peak_time"]) for r in rows(sweep)
                    if float(r["projectile.speed"]) == s]) for s in speeds]
    print(f"  peak_force ~ v0^{slope(speeds, peak):.2f}, peak_time ~ v0^{slope(speeds, tpk):.2f}"
          f" (means over packings, v0 = {speeds[0]}-{speeds[-1]} m/s)")


def scaling(sweep):
    rs = rows(sweep)
    base = {"projectile.radius": 0.01, "material.density": 1200.0,
            "material.kn": 11424.0, "projectile.speed": 4.0}
    for key in base:
        sel = [r for r in rs if all(float(r[k]) == base[k] for k in base if k != key)]
        xs = np.array([float(r[key]) for r in sel])
        if len(set(xs)) < 2:
            continue
        F = np.array([float(r["peak_force"]) for r in sel])
        t = np.array([float(r["peak_time"]) for r in sel])
        print(f"peak vs {key}: F ~ x^{slope(xs, F):.2f}, t ~ x^{slope(xs, t):.2f}"
              f" ({len(sel)} cases, {xs.min():g}-{xs.max():g})")


if __name__ == "__main__":
    for d in sys.argv[1:]:
        names = rows(d)[0].keys()
        if "material.kn" in names:
            scaling(d)
        else:
            drag(d)
