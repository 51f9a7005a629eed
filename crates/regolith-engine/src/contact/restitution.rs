//! Damping for a requested restitution coefficient, derived for the law as implemented.
//!
//! The textbook relation (seed Eq. 2.11, xi = -ln e / sqrt(ln^2 e + pi^2)) assumes the contact
//! ends when the overlap returns to zero. With the no-tension clamp, F_n = max(0, K d + C d'),
//! the contact ends earlier, when K d + C d' = 0, and the pair rebounds faster: e = 0.3 asked
//! gives about 0.40. Here the rebound of the clamped oscillator is computed exactly and inverted.

/// Restitution of a head-on collision under the clamped linear spring-dashpot with damping ratio
/// `xi` (C = 2 xi sqrt(m_eff K)).
///
/// Non-dimensional form: d'' = -(d + 2 xi d'), d(0) = 0, d'(0) = 1. For xi < 1 the solution is
/// d = exp(-xi t) sin(w t)/w with w = sqrt(1 - xi^2); the force vanishes where
/// tan(w t) = 2 xi w / (2 xi^2 - 1), and e = -d'(t*). For xi >= 1 the ODE is integrated.
pub fn clamped_restitution(xi: f64) -> f64 {
    if xi <= 0.0 {
        return 1.0;
    }
    if xi < 1.0 - 1e-9 {
        let w = (1.0 - xi * xi).sqrt();
        let theta = (2.0 * xi * w).atan2(2.0 * xi * xi - 1.0);
        let t = theta / w;
        let dv = (-xi * t).exp() * (theta.cos() - xi / w * theta.sin());
        return -dv;
    }
    // Overdamped: RK4 until the force K d + C d' turns negative.
    let (mut d, mut v) = (0.0f64, 1.0f64);
    let h = 1e-4 / xi.max(1.0);
    let acc = |d: f64, v: f64| -(d + 2.0 * xi * v);
    for _ in 0..10_000_000 {
        let (k1d, k1v) = (v, acc(d, v));
        let (k2d, k2v) = (v + 0.5 * h * k1v, acc(d + 0.5 * h * k1d, v + 0.5 * h * k1v));
        let (k3d, k3v) = (v + 0.5 * h * k2v, acc(d + 0.5 * h * k2d, v + 0.5 * h * k2v));
        let (k4d, k4v) = (v + h * k3v, acc(d + h * k3d, v + h * k3v));
        let dn = d + h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
        let vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if dn + 2.0 * xi * vn <= 0.0 {
            return (-vn).max(0.0);
        }
        d = dn;
        v = vn;
    }
    0.0
}

/// Damping ratio xi that makes the clamped law rebound with restitution `e` (0 < e <= 1),
/// by bisection on the monotone map xi -> e.
pub fn damping_ratio_for_restitution(e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while clamped_restitution(hi) > e && hi < 1e3 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if clamped_restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The textbook damping ratio of seed Eq. 2.11 (contact ending at zero overlap).
pub fn textbook_damping_ratio(e: f64) -> f64 {
    let l = e.ln();
    -l / (l * l + std::f64::consts::PI * std::f64::consts::PI).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn textbook_damping_rebounds_too_much_when_clamped() {
        // ARCHITECTURE.md "Physics conventions": asked 0.3 gives about 0.40 with the textbook
        // formula.
        let e = clamped_restitution(textbook_damping_ratio(0.3));
        assert!((e - 0.40).abs() < 0.02, "{e}");
    }

    #[test]
    fn inversion_round_trips() {
        for &e in &[0.05, 0.3, 0.6, 0.9, 0.99] {
            let xi = damping_ratio_for_restitution(e);
            assert!((clamped_restitution(xi) - e).abs() < 1e-6, "e={e} xi={xi}");
        }
    }

    #[test]
    fn analytic_and_integrated_branches_agree_near_critical() {
        let a = clamped_restitution(1.0 - 2e-9);
        let b = clamped_restitution(1.0);
        assert!((a - b).abs() < 1e-3, "{a} {b}");
    }
}
