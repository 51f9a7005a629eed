//! One disk's fit beside its pixels: the observed disk, the fitted model `a + b sin^2(pi N)`
//! from the solved forces, and their difference, side by side, so that a user can see where a
//! fit explains the fringes and where it does not.

use crate::render::Picture;
use crate::solve::{DiskProblem, DiskSolution, FIT_MASK};
use crate::stress::{principal_difference, stress, Load};

/// Gap between the panels [px of the output].
const GAP: usize = 4;

/// The model intensity `a + b sin^2(pi N)` of `solution` at pixel `(x, y)` of `problem`'s
/// image, averaged over `problem.supersample`^2 samples as the fit does near contacts.
pub fn model_pixel(problem: &DiskProblem, solution: &DiskSolution, x: usize, y: usize) -> f64 {
    let r = problem.radius;
    // Point loads in pixels: the force on the disk is n (-e) + t (e turned +90 degrees).
    let loads: Vec<Load> = problem
        .betas
        .iter()
        .zip(solution.normal.iter().zip(&solution.tangential))
        .map(|(b, (&n, &t))| {
            let (s, c) = b.sin_cos();
            Load {
                point: [problem.centre[0] + r * c, problem.centre[1] + r * s],
                force: [-n * c - t * s, -n * s + t * c],
            }
        })
        .collect();
    // stress() of a force in N at pixel distances is t sigma in N per pixel: times px per m,
    // over f_sigma, fringe orders.
    let per_order = problem.px_per_m / problem.fsigma;
    let ss = problem.supersample.max(1);
    let mut sum = 0.0;
    for sy in 0..ss {
        for sx in 0..ss {
            let q = [
                x as f64 + (sx as f64 + 0.5) / ss as f64,
                y as f64 + (sy as f64 + 0.5) / ss as f64,
            ];
            let n = principal_difference(stress(&loads, q)) * per_order;
            sum += (std::f64::consts::PI * n).sin().powi(2);
        }
    }
    solution.offset + solution.gain * sum / (ss * ss) as f64
}

/// Observed | fitted | difference for one disk, each panel the disk's square (inside
/// [`FIT_MASK`] of its radius; outside it black) enlarged `zoom` times, on a white strip. The
/// difference is grey where the fit is exact, brighter where the image is brighter than the
/// fit, darker where it is darker (0.5 + observed - fitted).
pub fn disk_comparison(
    plane: &[f32],
    w: usize,
    h: usize,
    problem: &DiskProblem,
    solution: &DiskSolution,
    zoom: usize,
) -> Picture {
    let zoom = zoom.max(1);
    let r = problem.radius;
    let side = (2.0 * r).ceil() as usize + 1;
    let x0 = (problem.centre[0] - r).floor();
    let y0 = (problem.centre[1] - r).floor();
    let panel = side * zoom;
    let width = 3 * panel + 2 * GAP;
    let mut data = vec![1.0f32; width * panel];
    let mask2 = (FIT_MASK * r).powi(2);
    for j in 0..side {
        for i in 0..side {
            let (xf, yf) = (x0 + i as f64, y0 + j as f64);
            let inside_image = xf >= 0.0 && yf >= 0.0 && (xf as usize) < w && (yf as usize) < h;
            let d2 =
                (xf + 0.5 - problem.centre[0]).powi(2) + (yf + 0.5 - problem.centre[1]).powi(2);
            let values = if inside_image && d2 <= mask2 {
                let (x, y) = (xf as usize, yf as usize);
                let observed = plane[y * w + x] as f64;
                let fitted = model_pixel(problem, solution, x, y);
                [observed, fitted, 0.5 + observed - fitted]
            } else {
                [0.0; 3]
            };
            for (p, v) in values.iter().enumerate() {
                let left = p * (panel + GAP);
                for dy in 0..zoom {
                    let row = (j * zoom + dy) * width;
                    for dx in 0..zoom {
                        data[row + left + i * zoom + dx] = v.clamp(0.0, 1.0) as f32;
                    }
                }
            }
        }
    }
    Picture {
        width: width as u32,
        height: panel as u32,
        channels: 1,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fitted_panel_of_the_true_forces_is_the_rendered_disk() {
        // A pair of forces off the axes and off the normals, rendered by the camera model (one
        // sample a pixel); the comparison at the true forces (gain 1, offset 0) shows the
        // rendered pixels again and a flat difference.
        const ALPHA: f64 = 0.3;
        let (plane, problem) = crate::solve::rendered_pair(ALPHA);
        // Physical tangential -F sin(alpha) (y up) is +F sin(alpha) in the pixel frame.
        let solution = DiskSolution {
            normal: vec![ALPHA.cos(); 2],
            tangential: vec![ALPHA.sin(); 2],
            residual: 0.0,
            gain: 1.0,
            offset: 0.0,
            pixels: 0,
            spread: 0.0,
            iterations: 0,
            body: 0.0,
        };
        let out = disk_comparison(&plane, 112, 112, &problem, &solution, 2);
        let width = out.width as usize;
        let panel = (width - 2 * GAP) / 3;
        let (mut worst, mut seen, mut lit) = (0.0f32, 0, 0);
        for y in 0..out.height as usize {
            for x in 0..panel {
                let [o, f, d] = [0, 1, 2].map(|p| out.data[y * width + p * (panel + GAP) + x]);
                if o == 0.0 && f == 0.0 {
                    continue;
                }
                seen += 1;
                lit += usize::from(o > 0.5);
                worst = worst.max((o - f).abs()).max((d - 0.5).abs());
            }
        }
        assert!(
            seen > 4 * 5000 && lit > 1000,
            "{seen} pixels compared, {lit} bright"
        );
        // The rendered pixel is stored in 8 bits: equal to within a half step.
        assert!(worst < 0.6 / 255.0, "largest difference {worst}");
    }
}
