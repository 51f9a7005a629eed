//! Plots of a calibration or design optimisation (`regolith calibrate`, `regolith optimize`):
//! the convergence (every evaluation and the best so far against the evaluation count) and
//! the loss profiles (each parameter's evaluations and their lower envelope), drawn with the
//! panels of [`crate::plot`].

use crate::canvas::{Align, Canvas, Rgb};
use crate::plot::{panel, Series};

/// Points as a scatter: NaN between them, so no two are joined (see [`crate::plot`]).
fn scatter(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut sx = Vec::with_capacity(2 * x.len());
    let mut sy = Vec::with_capacity(2 * x.len());
    for (&a, &b) in x.iter().zip(y) {
        sx.extend([a, f64::NAN]);
        sy.extend([b, f64::NAN]);
    }
    (sx, sy)
}

/// Convergence: `values[k]` of evaluation k+1 (dots) and the best so far (line).
pub fn convergence(title: &str, ylabel: &str, values: &[f64], best: &[f64]) -> Canvas {
    let (w, h) = (900u32, 520u32);
    let mut c = Canvas::new(w, h + 50);
    c.text(title, 20.0, 34.0, 24.0, Align::Left, Rgb::BLACK);
    let x: Vec<f64> = (1..=values.len()).map(|k| k as f64).collect();
    let (sx, sy) = scatter(&x, values);
    let series = [
        Series {
            x: &sx,
            y: &sy,
            color: Rgb(120, 150, 200),
            width: 1.5,
            label: "evaluation",
        },
        Series {
            x: &x,
            y: best,
            color: Rgb(200, 40, 30),
            width: 2.5,
            label: "best so far",
        },
    ];
    panel(
        &mut c,
        [0.0, 50.0, w as f32, h as f32],
        &series,
        "evaluation",
        ylabel,
    );
    c
}

/// One parameter's profile.
pub struct ProfilePanel {
    /// Axis label (the key and its verdict).
    pub xlabel: String,
    /// Values evaluated.
    pub x: Vec<f64>,
    /// Their losses.
    pub y: Vec<f64>,
    /// The lower envelope (slice centres and best loss; NaN where none).
    pub envelope: (Vec<f64>, Vec<f64>),
}

/// The profiles, one panel per parameter in a row of at most 3 columns.
pub fn profiles(title: &str, ylabel: &str, panels: &[ProfilePanel]) -> Canvas {
    let cols = panels.len().clamp(1, 3);
    let rows = panels.len().div_ceil(cols).max(1);
    let (pw, ph) = (560u32, 440u32);
    let mut c = Canvas::new(cols as u32 * pw, 50 + rows as u32 * ph);
    c.text(title, 20.0, 34.0, 24.0, Align::Left, Rgb::BLACK);
    for (k, p) in panels.iter().enumerate() {
        let (i, j) = (k % cols, k / cols);
        let rect = [
            i as f32 * pw as f32,
            50.0 + j as f32 * ph as f32,
            pw as f32,
            ph as f32,
        ];
        let (sx, sy) = scatter(&p.x, &p.y);
        let series = [
            Series {
                x: &sx,
                y: &sy,
                color: Rgb(120, 150, 200),
                width: 1.5,
                label: "",
            },
            Series {
                x: &p.envelope.0,
                y: &p.envelope.1,
                color: Rgb(200, 40, 30),
                width: 2.5,
                label: "profile",
            },
        ];
        panel(&mut c, rect, &series, &p.xlabel, ylabel);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plots_draw_and_encode() {
        let v = [3.0, 2.0, 2.5, 1.0];
        let c = convergence("t", "loss", &v, &[3.0, 2.0, 2.0, 1.0]);
        assert!(c.png().unwrap().len() > 1000);
        let p = ProfilePanel {
            xlabel: "x".into(),
            x: vec![0.1, 0.5, 0.9],
            y: vec![1.0, 0.1, 1.0],
            envelope: (vec![0.1, 0.5, 0.9], vec![1.0, 0.1, f64::NAN]),
        };
        assert!(profiles("t", "loss", &[p]).png().unwrap().len() > 1000);
    }
}
