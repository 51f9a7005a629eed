//! Analytic wall segments (force stage): lines that grains touch with the same contact law as
//! grain pairs, like LAMMPS `fix wall/gran`. A segment's ends act as rounded corners.

use crate::contact::ContactKinematics;

/// A straight wall from `a` to `b`. Grains may touch either side.
#[derive(Clone, Debug, PartialEq)]
pub struct Wall {
    /// First end \[m\].
    pub a: [f64; 2],
    /// Second end \[m\].
    pub b: [f64; 2],
    /// Time at which the wall disappears (column collapse) \[s\].
    pub remove_at: Option<f64>,
    /// Whether the wall is present now.
    pub active: bool,
    /// Total contact force the grains exert on the wall in the last force evaluation \[N\].
    pub load: [f64; 2],
}

impl Wall {
    /// A wall segment present from the start.
    pub fn new(a: [f64; 2], b: [f64; 2]) -> Self {
        Wall {
            a,
            b,
            remove_at: None,
            active: true,
            load: [0.0; 2],
        }
    }

    /// Closest point of the segment to `p`.
    #[inline]
    pub fn closest_point(&self, p: [f64; 2]) -> [f64; 2] {
        let ab = [self.b[0] - self.a[0], self.b[1] - self.a[1]];
        let len2 = ab[0] * ab[0] + ab[1] * ab[1];
        let s = if len2 > 0.0 {
            (((p[0] - self.a[0]) * ab[0] + (p[1] - self.a[1]) * ab[1]) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        [self.a[0] + s * ab[0], self.a[1] + s * ab[1]]
    }

    /// The contact of a grain (radius `r`, mass `mass`, at `pos` with velocity `vel` and spin
    /// `omega`) with the segment, as the force kernel sees it; `None` where they do not
    /// overlap. One definition for the force stage and the energy audit, which must agree.
    #[inline(always)]
    pub(crate) fn grain_contact(
        &self,
        pos: [f64; 2],
        vel: [f64; 2],
        omega: f64,
        r: f64,
        mass: f64,
        mu: f64,
    ) -> Option<ContactKinematics> {
        let cp = self.closest_point(pos);
        let (dx, dy) = (pos[0] - cp[0], pos[1] - cp[1]);
        let dist = (dx * dx + dy * dy).sqrt().max(1e-300);
        let overlap = r - dist;
        (overlap > 0.0).then_some(ContactKinematics {
            n_hat: [dx / dist, dy / dist],
            overlap,
            dv: vel,
            spin: omega * r,
            roll_rate: omega,
            meff: mass,
            reff: r,
            r_i: r,
            r_j: 0.0,
            mu,
        })
    }

    /// Distance from `p` to the segment \[m\].
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        let c = self.closest_point(p);
        ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt()
    }

    /// Length of the segment \[m\].
    pub fn length(&self) -> f64 {
        ((self.b[0] - self.a[0]).powi(2) + (self.b[1] - self.a[1]).powi(2)).sqrt()
    }
}

/// Walls of an open-topped box `[x0, x1] x [y0, ...)`: floor, left and right, each `height` tall.
pub fn open_box(x0: f64, x1: f64, y0: f64, height: f64) -> Vec<Wall> {
    vec![
        Wall::new([x0, y0], [x1, y0]),
        Wall::new([x0, y0], [x0, y0 + height]),
        Wall::new([x1, y0], [x1, y0 + height]),
    ]
}
