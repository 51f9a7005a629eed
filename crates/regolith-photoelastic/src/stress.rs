//! The stress field of a loaded disk and the light a circular polariscope lets through it.
//!
//! Each contact is a point load on the rim; its stress is the Flamant radial field of a point
//! force on a half-plane (Puckett and Daniels' form, as PEGS uses it),
//!
//! ```text
//! t sigma(x) = -(2 / pi) (F . r) r r^T / |r|^4,    r = x - p,
//! ```
//!
//! with `p` the contact point and `F` the force the contact applies to the disk. The disk's
//! field is the sum over its contacts. The complete disk solution adds an isotropic term
//! (equal on both principal stresses), which changes no fringe; like PeGS2 it is left out
//! (PeGS2 found its form wrong for forces off the normal). Stresses are per unit thickness
//! (`t sigma`, N/m), so the thickness cancels against the fringe value `f_sigma` [N/m per
//! fringe]: the fringe order is `N = t Delta sigma / f_sigma`, and a dark-field circular
//! polariscope passes `I = sin^2(pi N)` (bright field: `cos^2`).

use std::f64::consts::PI;

/// A point force on a disk's rim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    /// Where it acts \[m\].
    pub point: [f64; 2],
    /// The force applied to the disk \[N\] (compression points into the disk).
    pub force: [f64; 2],
}

/// One contact of a disk as the photoelastic literature describes it (PEGS's `beta`,
/// `alpha`): the angle of the contact point on the rim, the force magnitude, and the angle
/// of the force from the inward normal. Angles are counter-clockwise in the physical frame
/// (x right, y up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RimContact {
    /// Angle of the contact point on the rim \[rad\].
    pub beta: f64,
    /// Force magnitude \[N\].
    pub force: f64,
    /// Angle of the force from the inward normal \[rad\]; 0 is a purely normal push.
    pub alpha: f64,
}

impl RimContact {
    /// The load this contact puts on a disk of `radius` centred at `centre`.
    pub fn load(&self, centre: [f64; 2], radius: f64) -> Load {
        let (sb, cb) = self.beta.sin_cos();
        let dir = rotate([-cb, -sb], self.alpha);
        Load {
            point: [centre[0] + radius * cb, centre[1] + radius * sb],
            force: [self.force * dir[0], self.force * dir[1]],
        }
    }

    /// The contact of a force `force` \[N\] acting on the disk at the rim point in the direction
    /// `towards` (a vector from the centre to the contact point, any length).
    pub fn of_force(towards: [f64; 2], force: [f64; 2]) -> RimContact {
        let beta = towards[1].atan2(towards[0]);
        let magnitude = force[0].hypot(force[1]);
        let inward = [-beta.cos(), -beta.sin()];
        // Signed angle from the inward normal to the force.
        let cross = inward[0] * force[1] - inward[1] * force[0];
        let dot = inward[0] * force[0] + inward[1] * force[1];
        let alpha = if magnitude > 0.0 {
            cross.atan2(dot)
        } else {
            0.0
        };
        RimContact {
            beta,
            force: magnitude,
            alpha,
        }
    }

    /// Normal part of the force, compression positive \[N\].
    pub fn normal(&self) -> f64 {
        self.force * self.alpha.cos()
    }

    /// Tangential part of the force, positive where it turns the disk counter-clockwise \[N\].
    /// (The force is the inward normal turned counter-clockwise by `alpha`, which turns the
    /// disk clockwise: the tangential part is `-F sin(alpha)`.)
    pub fn tangential(&self) -> f64 {
        -self.force * self.alpha.sin()
    }
}

fn rotate(v: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// `t sigma` at `x` of a disk under `loads`: `[xx, yy, xy]` [N/m], tension positive, without
/// the isotropic term.
pub fn stress(loads: &[Load], x: [f64; 2]) -> [f64; 3] {
    let mut s = [0.0; 3];
    for l in loads {
        let rx = x[0] - l.point[0];
        let ry = x[1] - l.point[1];
        let r2 = rx * rx + ry * ry;
        let k = -(2.0 / PI) * (l.force[0] * rx + l.force[1] * ry) / (r2 * r2);
        s[0] += k * rx * rx;
        s[1] += k * ry * ry;
        s[2] += k * rx * ry;
    }
    s
}

/// `t Delta sigma = t (sigma_1 - sigma_2)` of a stress `[xx, yy, xy]` [N/m].
pub fn principal_difference(s: [f64; 3]) -> f64 {
    let a = s[0] - s[1];
    let b = 2.0 * s[2];
    (a * a + b * b).sqrt()
}

/// The fringe order at `x`: `t Delta sigma / f_sigma`.
pub fn fringe_order(loads: &[Load], x: [f64; 2], fsigma: f64) -> f64 {
    principal_difference(stress(loads, x)) / fsigma
}

/// Which circular polariscope: crossed (dark field) or parallel (bright field) analyser.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// `I = sin^2(pi N)`: unloaded material is dark.
    Dark,
    /// `I = cos^2(pi N)`: unloaded material is bright.
    Bright,
}

impl Field {
    /// Keywords (`photoelastic.field`), in the order messages list them.
    pub const NAMES: [&'static str; 2] = regolith_formats::photoelastic::FIELD_NAMES;

    /// Field by keyword.
    pub fn from_name(s: &str) -> Option<Field> {
        match s {
            "dark" => Some(Field::Dark),
            "bright" => Some(Field::Bright),
            _ => None,
        }
    }

    /// Its keyword.
    pub fn name(self) -> &'static str {
        match self {
            Field::Dark => "dark",
            Field::Bright => "bright",
        }
    }

    /// Transmitted intensity (0..1) at fringe order `order`.
    pub fn intensity(self, order: f64) -> f64 {
        let s = (PI * order).sin();
        match self {
            Field::Dark => s * s,
            Field::Bright => 1.0 - s * s,
        }
    }
}

/// Spreads a point load over a contact of half-width `half_width` \[m\] on the rim of a disk
/// (`centre`, `radius`): `pieces` loads along the rim with the elliptical weights of a Hertz
/// line contact, the same direction and the same total force. Soft disks touch over a width,
/// and a spread load removes the point load's infinitely dense fringes at the contact.
pub fn spread(
    load: Load,
    centre: [f64; 2],
    radius: f64,
    half_width: f64,
    pieces: usize,
) -> Vec<Load> {
    if half_width <= 0.0 || pieces < 2 {
        return vec![load];
    }
    let beta = (load.point[1] - centre[1]).atan2(load.point[0] - centre[0]);
    let span = (half_width / radius).min(0.5);
    // Midpoints of equal slices of [-1, 1], weighted by sqrt(1 - s^2).
    let nodes: Vec<(f64, f64)> = (0..pieces)
        .map(|k| {
            let s = -1.0 + (2 * k + 1) as f64 / pieces as f64;
            (s, (1.0 - s * s).sqrt())
        })
        .collect();
    let total: f64 = nodes.iter().map(|n| n.1).sum();
    nodes
        .iter()
        .map(|&(s, w)| {
            let b = beta + s * span;
            Load {
                point: [centre[0] + radius * b.cos(), centre[1] + radius * b.sin()],
                force: [load.force[0] * w / total, load.force[1] * w / total],
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Brazil test in closed form (Frocht, Photoelasticity vol. 2; Timoshenko and Goodier
    /// sec. 41): a disk of radius `r` under a diametric pair `p` [N] at (0, +-r), stresses per
    /// unit thickness, tension positive, isotropic term included.
    fn brazil(p: f64, r: f64, x: f64, y: f64) -> [f64; 3] {
        let d = 2.0 * r;
        let r1 = x * x + (r - y) * (r - y);
        let r2 = x * x + (r + y) * (r + y);
        let c = -2.0 * p / PI;
        let sxx = c * ((r - y) * x * x / (r1 * r1) + (r + y) * x * x / (r2 * r2) - 1.0 / d);
        let syy = c * ((r - y).powi(3) / (r1 * r1) + (r + y).powi(3) / (r2 * r2) - 1.0 / d);
        let sxy = -c * ((r - y).powi(2) * x / (r1 * r1) - (r + y).powi(2) * x / (r2 * r2));
        [sxx, syy, sxy]
    }

    fn diametric(p: f64, r: f64) -> [Load; 2] {
        [
            Load {
                point: [0.0, r],
                force: [0.0, -p],
            },
            Load {
                point: [0.0, -r],
                force: [0.0, p],
            },
        ]
    }

    #[test]
    fn brazil_test_matches_the_closed_form_away_from_the_loads() {
        let (p, r) = (2.7, 0.007);
        let loads = diametric(p, r);
        let mut worst = 0.0f64;
        let n = 41;
        for i in 0..n {
            for j in 0..n {
                let x = -r + 2.0 * r * i as f64 / (n - 1) as f64;
                let y = -r + 2.0 * r * j as f64 / (n - 1) as f64;
                // More than a "pixel" (r/50) from both loads and inside the rim, where the
                // difference of principal stresses falls to zero (rounding only).
                let near = (x * x + (y - r).powi(2))
                    .min(x * x + (y + r).powi(2))
                    .sqrt();
                if (x * x + y * y).sqrt() >= 0.98 * r || near < r / 50.0 {
                    continue;
                }
                let want = principal_difference(brazil(p, r, x, y));
                let got = principal_difference(stress(&loads, [x, y]));
                worst = worst.max((got - want).abs() / want);
            }
        }
        assert!(worst < 1e-9, "worst relative error {worst:e}");
    }

    #[test]
    fn fringe_order_at_the_centre_is_8f_over_pi_d_fsigma() {
        for &(p, r, fs) in &[
            (1.0, 0.007, 140.0),
            (3.46, 0.007, 100.0),
            (0.2, 0.004, 60.0),
        ] {
            let n = fringe_order(&diametric(p, r), [0.0, 0.0], fs);
            let want = 8.0 * p / (PI * 2.0 * r * fs);
            assert!((n - want).abs() <= 1e-12 * want, "{n} vs {want}");
            let i = Field::Dark.intensity(n);
            assert!((i - (PI * want).sin().powi(2)).abs() < 1e-12);
            assert!((Field::Bright.intensity(n) - (1.0 - i)).abs() < 1e-15);
        }
    }

    #[test]
    fn rim_contact_round_trips_and_splits_into_normal_and_tangential() {
        let c = RimContact {
            beta: 2.1,
            force: 1.7,
            alpha: -0.3,
        };
        let centre = [0.01, -0.02];
        let l = c.load(centre, 0.005);
        let back = RimContact::of_force([l.point[0] - centre[0], l.point[1] - centre[1]], l.force);
        assert!((back.beta - c.beta).abs() < 1e-12);
        assert!((back.force - c.force).abs() < 1e-12);
        assert!((back.alpha - c.alpha).abs() < 1e-12);
        assert!((c.normal().hypot(c.tangential()) - c.force).abs() < 1e-12);
    }

    #[test]
    fn a_spread_load_keeps_the_total_force_and_tends_to_the_point_load_far_away() {
        let (p, r) = (1.0, 0.007);
        let [top, bottom] = diametric(p, r);
        let pieces = spread(top, [0.0, 0.0], r, 0.05 * r, 8);
        let fy: f64 = pieces.iter().map(|l| l.force[1]).sum();
        assert!((fy + p).abs() < 1e-12);
        let mut spread_loads = pieces.clone();
        spread_loads.extend(spread(bottom, [0.0, 0.0], r, 0.05 * r, 8));
        let far = [0.3 * r, 0.1 * r];
        let a = principal_difference(stress(&diametric(p, r), far));
        let b = principal_difference(stress(&spread_loads, far));
        assert!((a - b).abs() / a < 2e-3, "{a} vs {b}");
    }
}
