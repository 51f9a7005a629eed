//! The camera noise of an image, estimated from its disks' pixels: what a fit that matches
//! the fringes still leaves as its residual.

use crate::centres::Centre;

/// Fraction of the radius whose pixels count: inside the rim's edge against the background.
const INSIDE: f64 = 0.9;

/// Standard deviation of the pixel noise over the disks' interiors: the median absolute
/// fourth difference along rows (`1 -4 6 -4 1`) over 0.6745 sqrt 70 (its value for Gaussian
/// noise). Fourth differences leave out shading and fringes wider than several pixels; the
/// median, the disks whose fringes crowd. 0 without interior pixels.
pub fn noise_level(plane: &[f32], w: usize, h: usize, centres: &[Centre]) -> f64 {
    let mut d = Vec::new();
    for c in centres {
        let r = INSIDE * c.r;
        let y0 = (c.y - r).floor().max(0.0) as usize;
        let y1 = ((c.y + r).ceil().max(0.0) as usize).min(h.saturating_sub(1));
        for y in y0..=y1 {
            let dy = y as f64 + 0.5 - c.y;
            if dy.abs() > r {
                continue;
            }
            let half = (r * r - dy * dy).sqrt();
            // Columns with two neighbours either side in the picture.
            let x0 = (c.x - half).ceil().max(2.0) as usize;
            let x1 = ((c.x + half).floor().max(0.0) as usize).min(w.saturating_sub(3));
            let at = |x: usize| plane[y * w + x] as f64;
            for x in x0..=x1 {
                let fourth =
                    at(x - 2) - 4.0 * at(x - 1) + 6.0 * at(x) - 4.0 * at(x + 1) + at(x + 2);
                d.push(fourth.abs());
            }
        }
    }
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    let (_, median, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    *median / (0.6745 * 70f64.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disk() -> Centre {
        Centre {
            x: 50.0,
            y: 50.0,
            r: 40.0,
            edge: false,
            id: None,
        }
    }

    #[test]
    fn gaussian_noise_on_smooth_fringes_is_measured() {
        let (w, h) = (100, 100);
        let mut rng = regolith_testbeds::shapes::SplitMix::new(11);
        for sigma in [0.02, 0.05, 0.1] {
            let plane: Vec<f32> = (0..w * h)
                .map(|k| {
                    let (x, y) = ((k % w) as f64, (k / w) as f64);
                    // Fringes 12 px apart and Gaussian noise (Box-Muller).
                    let fringe = 0.5 + 0.3 * (0.5 * (x + 0.3 * y)).sin();
                    let (u, v) = (rng.uniform().max(1e-12), rng.uniform());
                    let g = (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos();
                    (fringe + sigma * g) as f32
                })
                .collect();
            let n = noise_level(&plane, w, h, &[disk()]);
            assert!((n / sigma - 1.0).abs() < 0.1, "sigma {sigma}: {n}");
        }
    }

    #[test]
    fn noise_free_fringes_have_little_noise() {
        let (w, h) = (100, 100);
        let plane: Vec<f32> = (0..w * h)
            .map(|k| (0.5 + 0.3 * (0.5 * (k % w) as f64).sin()) as f32)
            .collect();
        let n = noise_level(&plane, w, h, &[disk()]);
        assert!(n < 0.005, "{n}");
    }
}
