//! Wheel performance metrics (seed Eq. 3.4-3.8; ARCHITECTURE.md "Physics conventions") sampled
//! from the
//! world, the `timeseries.csv` row and the drive-phase summary computed from those rows.
//!
//! Angular quantities are in the forward sense of [`crate::control`]: `omega` > 0 turns the
//! wheel toward +x, `torque_input` > 0 drives it forward. `torque_reaction` tau_R is the
//! soil's contact torque on the wheel in that sense (negative while the soil resists the
//! rotation). `power` = tau_R omega (Eq. 3.7) is therefore negative when the soil takes energy
//! from the wheel; its magnitude is the power spent in the soil. Tractive efficiency (Eq. 3.8)
//! uses magnitudes and is not affected by the sign.

use crate::observe::soil;
use regolith_engine::bodies::Body;
use regolith_engine::world::World;

/// Slip ratio (Eq. 3.4) of a wheel of radius `radius` turning at `omega` (forward) while its
/// centre moves at `vx`: `1 - vx / (R omega)` when `vx < R omega` (driving), `(R omega - vx) /
/// vx` when `vx > R omega` (skidding). Defined as 0 when `vx = R omega` (including a wheel at
/// rest, omega = vx = 0). A wheel spinning in place gives 1, a locked wheel sliding gives -1.
/// The wheel's sense of rotation defines forward (the direction of travel when it does not
/// turn): a wheel turning backward (omega < 0) uses the same formula with both signs flipped.
/// The value is clamped to [-1, 1]: a wheel turning forward while it is pushed backward
/// (vx < 0 < omega) has slip 1.
pub fn slip(vx: f64, radius: f64, omega: f64) -> f64 {
    let (mut v, mut w) = (vx, radius * omega);
    if w < 0.0 || (w == 0.0 && v < 0.0) {
        v = -v;
        w = -w;
    }
    let s = if v == w {
        0.0
    } else if v < w {
        1.0 - v / w
    } else {
        (w - v) / v
    };
    s.clamp(-1.0, 1.0)
}

/// Height of the free surface of a bed [m]: the bed's grains are binned by centre x into
/// columns four largest radii wide; each column's height is its highest grain top (y + r);
/// the surface is the mean over the columns, leaving out the first and last column (wall
/// effects) and any column whose centre lies within `exclude` = (x, half width) (the wheel's
/// dent and heap). Grains above the mean of the bed's top by more than 10 radii (ejected
/// grains) are ignored.
pub fn surface_height(world: &World, exclude: Option<(f64, f64)>) -> f64 {
    let g = &world.grains;
    let n = g.n_free;
    if n == 0 {
        return 0.0;
    }
    let rmax = g.radius[..n].iter().cloned().fold(0.0f64, f64::max);
    let (x0, x1) = g.x[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    let width = 4.0 * rmax;
    let bins = (((x1 - x0) / width).floor() as usize + 1).max(1);
    let mut top = vec![f64::NEG_INFINITY; bins];
    for i in 0..n {
        let b = (((g.x[i] - x0) / width) as usize).min(bins - 1);
        top[b] = top[b].max(g.y[i] + g.radius[i]);
    }
    let keep = |b: usize| -> bool {
        let c = x0 + (b as f64 + 0.5) * width;
        let inner = bins < 3 || (b > 0 && b + 1 < bins);
        let away = exclude.is_none_or(|(xc, h)| (c - xc).abs() > h);
        inner && away && top[b].is_finite()
    };
    let mean = |limit: f64| -> f64 {
        let v: Vec<f64> = (0..bins)
            .filter(|&b| keep(b) && top[b] <= limit)
            .map(|b| top[b])
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let first = mean(f64::INFINITY);
    let second = mean(first + 10.0 * rmax);
    if second.is_finite() {
        second
    } else if first.is_finite() {
        first
    } else {
        g.y[..n]
            .iter()
            .zip(&g.radius[..n])
            .map(|(y, r)| y + r)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Columns of the wheel's `timeseries.csv` (README.md), in order.
pub const COLUMNS: [&str; 15] = [
    "t",
    "x",
    "y",
    "vx",
    "vy",
    "omega",
    "slip",
    "sinkage",
    "gross_traction",
    "drawbar_pull",
    "torque_input",
    "torque_reaction",
    "power",
    "max_contact_force",
    "high_force_grains",
];

/// One sample of the wheel and the soil; fields are the [`COLUMNS`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelRow {
    /// Time since the start of the drive phase [s].
    pub t: f64,
    /// Wheel centre X_w [m].
    pub x: f64,
    /// Wheel centre Y_w [m].
    pub y: f64,
    /// Travel speed V_x [m/s].
    pub vx: f64,
    /// Vertical speed [m/s].
    pub vy: f64,
    /// Angular velocity, forward sense [rad/s].
    pub omega: f64,
    /// Slip ratio (Eq. 3.4).
    pub slip: f64,
    /// Initial surface height - (Y_w - R) [m].
    pub sinkage: f64,
    /// Sum of positive x contact forces (Eq. 3.5) [N].
    pub gross_traction: f64,
    /// Sum of x contact forces (Eq. 3.6) [N].
    pub drawbar_pull: f64,
    /// Driving torque, forward sense [N m].
    pub torque_input: f64,
    /// Contact (reaction) torque tau_R, forward sense [N m].
    pub torque_reaction: f64,
    /// tau_R omega (Eq. 3.7) [W].
    pub power: f64,
    /// Largest contact force in the world [N].
    pub max_contact_force: f64,
    /// Grains whose contact-force resultant exceeds `observe.high_force`.
    pub high_force_grains: f64,
}

impl WheelRow {
    /// Values in [`COLUMNS`] order.
    pub fn values(&self) -> [f64; 15] {
        [
            self.t,
            self.x,
            self.y,
            self.vx,
            self.vy,
            self.omega,
            self.slip,
            self.sinkage,
            self.gross_traction,
            self.drawbar_pull,
            self.torque_input,
            self.torque_reaction,
            self.power,
            self.max_contact_force,
            self.high_force_grains,
        ]
    }

    /// A row from values in [`COLUMNS`] order.
    pub fn from_values(v: [f64; 15]) -> Self {
        WheelRow {
            t: v[0],
            x: v[1],
            y: v[2],
            vx: v[3],
            vy: v[4],
            omega: v[5],
            slip: v[6],
            sinkage: v[7],
            gross_traction: v[8],
            drawbar_pull: v[9],
            torque_input: v[10],
            torque_reaction: v[11],
            power: v[12],
            max_contact_force: v[13],
            high_force_grains: v[14],
        }
    }
}

/// What a wheel sample needs besides the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelProbe {
    /// Nominal radius R [m].
    pub radius: f64,
    /// Initial surface height [m] (see [`surface_height`]).
    pub surface: f64,
    /// `observe.high_force` [N].
    pub high_force: f64,
}

/// Gross traction (seed Eq. 3.6): the sum of the positive x components of the contact forces
/// on the body's circles, from the pair forces of the last force evaluation [N].
pub fn gross_traction(world: &World, body: &Body) -> f64 {
    let p = &world.neighbors.pairs;
    let mut sum = 0.0;
    for e in body.elements() {
        for (k, is_i) in p.pairs_of(e) {
            let f = if is_i { p.fx[k] } else { -p.fx[k] };
            sum += f.max(0.0);
        }
    }
    sum
}

impl WheelProbe {
    /// Samples the wheel `body` at time `t` (since the drive started) with the drive's torque
    /// input `torque_input` (forward sense).
    pub fn sample(&self, world: &World, body: &Body, t: f64, torque_input: f64) -> WheelRow {
        let omega = -body.omega;
        let tau_r = -body.contact_torque;
        WheelRow {
            t,
            x: body.pos[0],
            y: body.pos[1],
            vx: body.vel[0],
            vy: body.vel[1],
            omega,
            slip: slip(body.vel[0], self.radius, omega),
            sinkage: self.surface - (body.pos[1] - self.radius),
            gross_traction: gross_traction(world, body),
            drawbar_pull: body.contact_force[0],
            torque_input,
            torque_reaction: tau_r,
            power: tau_r * omega,
            max_contact_force: soil::max_contact_force(world),
            high_force_grains: soil::high_force_grains(world, self.high_force) as f64,
        }
    }
}

/// Drive-phase summary (the `summary.json` wheel keys of README.md), computed from the sampled
/// rows so
/// that every mean is the mean of its timeseries column.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelSummary {
    /// Free grains.
    pub grains: usize,
    /// Steps taken (settle and drive).
    pub steps: u64,
    /// Simulated time (settle and drive) [s].
    pub sim_time: f64,
    /// Wall-clock time of the run [s] (0 when not measured).
    pub wall_seconds: f64,
    /// Mean of `slip`.
    pub mean_slip: f64,
    /// Mean of `sinkage` [m].
    pub mean_sinkage: f64,
    /// Mean of `gross_traction` [N].
    pub mean_gross_traction: f64,
    /// Mean of `drawbar_pull` [N].
    pub mean_drawbar_pull: f64,
    /// Mean of `torque_input` [N m].
    pub mean_torque: f64,
    /// Mean of `power` [W] (negative: the soil takes energy, see the module notes).
    pub mean_power: f64,
    /// |sum drawbar_pull vx| / |sum power| over the rows (Eq. 3.8); 0 when no power.
    pub tractive_efficiency: f64,
    /// X_w of the last row minus X_w at the start of the drive [m].
    pub distance: f64,
}

impl WheelSummary {
    /// Summary of `rows`, the drive starting with the wheel at `x_start`. Run figures
    /// (grains, steps, times) are left at 0 for the caller.
    pub fn from_rows(rows: &[WheelRow], x_start: f64) -> Self {
        let n = rows.len().max(1) as f64;
        let mean = |f: fn(&WheelRow) -> f64| rows.iter().map(f).sum::<f64>() / n;
        let work: f64 = rows.iter().map(|r| r.drawbar_pull * r.vx).sum();
        let power: f64 = rows.iter().map(|r| r.power).sum();
        WheelSummary {
            mean_slip: mean(|r| r.slip),
            mean_sinkage: mean(|r| r.sinkage),
            mean_gross_traction: mean(|r| r.gross_traction),
            mean_drawbar_pull: mean(|r| r.drawbar_pull),
            mean_torque: mean(|r| r.torque_input),
            mean_power: mean(|r| r.power),
            tractive_efficiency: if power != 0.0 {
                work.abs() / power.abs()
            } else {
                0.0
            },
            distance: rows.last().map_or(0.0, |r| r.x - x_start),
            ..WheelSummary::default()
        }
    }

    /// The documented `summary.json` keys after `scenario`, in order, with their values.
    pub fn pairs(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("grains", self.grains as f64),
            ("steps", self.steps as f64),
            ("sim_time", self.sim_time),
            ("wall_seconds", self.wall_seconds),
            ("mean_slip", self.mean_slip),
            ("mean_sinkage", self.mean_sinkage),
            ("mean_gross_traction", self.mean_gross_traction),
            ("mean_drawbar_pull", self.mean_drawbar_pull),
            ("mean_torque", self.mean_torque),
            ("mean_power", self.mean_power),
            ("tractive_efficiency", self.tractive_efficiency),
            ("distance", self.distance),
        ]
    }
}

/// The rows with every column but `t` smoothed by a Savitzky-Golay filter (the seed filters
/// its plotted series with the same parameters for every run).
pub fn filter_rows(
    rows: &[WheelRow],
    window: usize,
    order: usize,
) -> Result<Vec<WheelRow>, crate::filter::FilterError> {
    let f = crate::filter::SavitzkyGolay::new(window, order)?;
    let mut out: Vec<[f64; 15]> = rows.iter().map(|r| r.values()).collect();
    for c in 1..COLUMNS.len() {
        let col: Vec<f64> = rows.iter().map(|r| r.values()[c]).collect();
        for (o, v) in out.iter_mut().zip(f.apply(&col)) {
            o[c] = v;
        }
    }
    Ok(out.into_iter().map(WheelRow::from_values).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slip_both_branches() {
        // Driving: V_x < R omega.
        assert!((slip(0.15, 0.1, 2.0) - 0.25).abs() < 1e-15);
        assert!((slip(0.2, 0.1, 2.0)).abs() < 1e-15);
        // Skidding: V_x > R omega -> (R omega - V_x) / V_x.
        assert!((slip(0.25, 0.1, 2.0) - (0.2 - 0.25) / 0.25).abs() < 1e-15);
        // Limits and the defined points.
        assert_eq!(slip(0.0, 0.1, 0.0), 0.0);
        assert_eq!(slip(0.0, 0.1, 2.0), 1.0);
        assert_eq!(slip(0.1, 0.1, 0.0), -1.0);
        // Backward travel mirrors forward travel.
        assert!((slip(-0.15, 0.1, -2.0) - 0.25).abs() < 1e-15);
        assert_eq!(slip(-0.1, 0.1, 0.0), -1.0);
        // Pushed backward while turning forward: full slip.
        assert_eq!(slip(-0.05, 0.1, 2.0), 1.0);
    }

    #[test]
    fn summary_is_the_mean_of_its_rows() {
        let rows: Vec<WheelRow> = (1..=7)
            .map(|k| {
                let k = k as f64;
                WheelRow {
                    t: 0.01 * k,
                    x: 0.1 + 0.002 * k,
                    vx: 0.2,
                    omega: 2.0,
                    slip: 0.1 * k,
                    sinkage: 0.001 * k,
                    gross_traction: 3.0 + k,
                    drawbar_pull: k - 2.0,
                    torque_input: 0.5 * k,
                    torque_reaction: -0.5 * k,
                    power: -k,
                    ..WheelRow::default()
                }
            })
            .collect();
        let s = WheelSummary::from_rows(&rows, 0.1);
        assert!((s.mean_slip - 0.4).abs() < 1e-12);
        assert!((s.mean_gross_traction - 7.0).abs() < 1e-12);
        assert!((s.mean_power + 4.0).abs() < 1e-12);
        assert!((s.distance - 0.014).abs() < 1e-12);
        assert!((s.tractive_efficiency - (0.2 * 14.0) / 28.0).abs() < 1e-12);
    }

    #[test]
    fn filtered_rows_keep_time_and_length() {
        let rows: Vec<WheelRow> = (0..30)
            .map(|k| WheelRow {
                t: k as f64,
                slip: (k % 2) as f64,
                ..WheelRow::default()
            })
            .collect();
        let f = filter_rows(&rows, 9, 2).unwrap();
        assert_eq!(f.len(), 30);
        assert_eq!(f[7].t, 7.0);
        assert!((f[15].slip - 0.5).abs() < 0.1);
    }
}
