//! `maps.png` of `regolith rft calibrate`: the measured maps beside the generic form at the
//! fitted scale factor, alpha_x above alpha_z, each row on one colour scale, beta across and
//! gamma up.

use regolith_rft::calibrate::Calibration;
use regolith_viz::canvas::{Align, Canvas, Rgb};
use regolith_viz::colormap::colormap;

const CELL: f32 = 36.0;
const MARGIN: f32 = 60.0;
const GAP: f32 = 80.0;

/// The picture as PNG bytes.
pub fn maps_png(c: &Calibration) -> Result<Vec<u8>, String> {
    let mut betas: Vec<f64> = c.points.iter().map(|p| p.beta_deg).collect();
    let mut gammas: Vec<f64> = c.points.iter().map(|p| p.gamma_deg).collect();
    for v in [&mut betas, &mut gammas] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    let (nb, ng) = (betas.len().max(1) as f32, gammas.len().max(1) as f32);
    let (pw, ph) = (nb * CELL, ng * CELL);
    let width = (2.0 * pw + GAP + 2.0 * MARGIN) as u32;
    let height = (2.0 * ph + GAP + 2.0 * MARGIN) as u32;
    let mut cv = Canvas::new(width, height);
    let generic = |p: &regolith_rft::calibrate::Point| {
        c.scale
            .map
            .alpha(p.beta_deg.to_radians(), p.gamma_deg.to_radians())
    };
    for row in 0..2 {
        let value = |p: &regolith_rft::calibrate::Point, model: bool| -> f64 {
            match (row, model) {
                (0, false) => p.alpha_x.0,
                (0, true) => generic(p).0,
                (_, false) => p.alpha_z.0,
                (_, true) => generic(p).1,
            }
        };
        let all = c
            .points
            .iter()
            .flat_map(|p| [value(p, false), value(p, true)]);
        let (lo, hi) = all
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let top = MARGIN + row as f32 * (ph + GAP);
        for (col, model) in [false, true].into_iter().enumerate() {
            let left = MARGIN + col as f32 * (pw + GAP);
            for p in &c.points {
                let i = betas.iter().position(|&b| b == p.beta_deg).unwrap_or(0) as f32;
                let j = gammas.iter().position(|&g| g == p.gamma_deg).unwrap_or(0) as f32;
                let t = (value(p, model) - lo) / span;
                cv.rect(
                    left + i * CELL,
                    top + (ng - 1.0 - j) * CELL,
                    CELL,
                    CELL,
                    colormap(t),
                );
            }
            cv.rect_outline(left, top, pw, ph, 1.0, Rgb::BLACK);
            let name = if row == 0 { "alpha_x" } else { "alpha_z" };
            let what = if model {
                "generic form, fitted zeta"
            } else {
                "DEM"
            };
            cv.text(
                &format!("{name}: {what}"),
                left + 0.5 * pw,
                top - 8.0,
                14.0,
                Align::Center,
                Rgb::BLACK,
            );
            axes(&mut cv, [left, top, pw, ph], &betas, &gammas);
        }
        cv.text(
            &format!("{lo:.3e} .. {hi:.3e} N/m^3"),
            MARGIN + pw + 0.5 * GAP,
            top + ph + 46.0,
            11.0,
            Align::Center,
            Rgb::BLACK,
        );
    }
    cv.text(
        "beta across, gamma up [degrees]",
        MARGIN,
        18.0,
        12.0,
        Align::Left,
        Rgb::BLACK,
    );
    cv.png()
}

/// The beta label under a map at `[left, top, width, height]` and the first and last beta
/// and gamma values beside it.
fn axes(cv: &mut Canvas, at: [f32; 4], betas: &[f64], gammas: &[f64]) {
    let [left, top, pw, ph] = at;
    let ng = gammas.len().max(1) as f32;
    cv.text(
        "beta",
        left + 0.5 * pw,
        top + ph + 16.0,
        12.0,
        Align::Center,
        Rgb::BLACK,
    );
    for (k, b) in betas.iter().enumerate() {
        if k == 0 || k + 1 == betas.len() {
            let x = left + (k as f32 + 0.5) * CELL;
            cv.text(
                &format!("{b:.0}"),
                x,
                top + ph + 30.0,
                10.0,
                Align::Center,
                Rgb::BLACK,
            );
        }
    }
    for (k, g) in gammas.iter().enumerate() {
        if k == 0 || k + 1 == gammas.len() {
            let y = top + (ng - 0.5 - k as f32) * CELL + 4.0;
            cv.text(
                &format!("{g:.0}"),
                left - 4.0,
                y,
                10.0,
                Align::Right,
                Rgb::BLACK,
            );
        }
    }
}
