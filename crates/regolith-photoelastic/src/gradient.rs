//! G^2, the gradient-squared force proxy (Howell, Behringer and Veje 1999): the mean over a
//! disk's pixels of `|grad I|^2` by Majmudar's four-direction stencil,
//!
//! ```text
//! |grad I|^2 = 1/4 [ (dI_x / 2)^2 + (dI_y / 2)^2 + (dI_d1 / 2 sqrt 2)^2 + (dI_d2 / 2 sqrt 2)^2 ]
//! ```
//!
//! with central differences along x, y and both diagonals. The mean (not the sum) does not
//! grow with the disk's pixel count; `g2_per_radius` (G^2 times the radius in pixels, squared:
//! the gradient per disk radius rather than per pixel) does not change with the resolution
//! either, so it compares disks of different sizes and pictures of different scales.

use crate::centres::Centre;

/// Fraction of the radius whose pixels count (PEGS's mask): the rim itself is left out, its
/// edge against the background is not a fringe.
pub const MASK: f64 = 0.96;

/// Radius of the disc near a contact whose G^2 is that contact's, as a fraction of the disk
/// radius (PEGS: about 10 px on disks of about 50 px).
pub const CONTACT_DISC: f64 = 0.2;

/// `|grad I|^2` at an interior pixel of a plane `w` wide.
#[inline]
fn gradient_squared(plane: &[f32], w: usize, x: usize, y: usize) -> f64 {
    let at = |xx: usize, yy: usize| plane[yy * w + xx] as f64;
    let gx = (at(x + 1, y) - at(x - 1, y)) / 2.0;
    let gy = (at(x, y + 1) - at(x, y - 1)) / 2.0;
    let d = 2.0 * std::f64::consts::SQRT_2;
    let g1 = (at(x + 1, y + 1) - at(x - 1, y - 1)) / d;
    let g2 = (at(x + 1, y - 1) - at(x - 1, y + 1)) / d;
    0.25 * (gx * gx + gy * gy + g1 * g1 + g2 * g2)
}

/// Mean `|grad I|^2` over the interior pixels whose centres lie within `radius` of `centre`
/// (pixel coordinates, continuous) and, when `within` is given, also within that disc; the
/// pixel count beside it.
pub fn mean_g2(
    plane: &[f32],
    w: usize,
    h: usize,
    centre: [f64; 2],
    radius: f64,
    within: Option<([f64; 2], f64)>,
) -> (f64, usize) {
    if w < 3 || h < 3 {
        return (0.0, 0);
    }
    let x0 = ((centre[0] - radius).floor().max(1.0)) as usize;
    let x1 = ((centre[0] + radius).ceil().min((w - 2) as f64)) as usize;
    let y0 = ((centre[1] - radius).floor().max(1.0)) as usize;
    let y1 = ((centre[1] + radius).ceil().min((h - 2) as f64)) as usize;
    let (mut sum, mut n) = (0.0, 0usize);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let inside = |c: [f64; 2], r: f64| (px - c[0]).powi(2) + (py - c[1]).powi(2) <= r * r;
            if !inside(centre, radius) || within.is_some_and(|(c, r)| !inside(c, r)) {
                continue;
            }
            sum += gradient_squared(plane, w, x, y);
            n += 1;
        }
    }
    (if n > 0 { sum / n as f64 } else { 0.0 }, n)
}

/// G^2 of one disk.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskG2 {
    /// Mean `|grad I|^2` over the disk's mask [per px^2].
    pub g2: f64,
    /// `g2 * r_px^2`: the same per disk radius, independent of the resolution.
    pub g2_per_radius: f64,
    /// Pixels counted.
    pub pixels: usize,
}

/// G^2 of the disk `c` in `plane`.
pub fn disk_g2(plane: &[f32], w: usize, h: usize, c: &Centre) -> DiskG2 {
    let (g2, pixels) = mean_g2(plane, w, h, [c.x, c.y], MASK * c.r, None);
    DiskG2 {
        g2,
        g2_per_radius: g2 * c.r * c.r,
        pixels,
    }
}

/// G^2 of the contact of disk `c` at rim angle `beta_image` (pixel frame, row down: the
/// physical angle negated): the mean in a disc of [`CONTACT_DISC`] radii just inside the rim.
pub fn contact_g2(plane: &[f32], w: usize, h: usize, c: &Centre, beta_image: f64) -> DiskG2 {
    let rho = CONTACT_DISC * c.r;
    let reach = MASK * c.r - rho;
    let at = [
        c.x + reach * beta_image.cos(),
        c.y + reach * beta_image.sin(),
    ];
    let (g2, pixels) = mean_g2(plane, w, h, at, rho, Some(([c.x, c.y], MASK * c.r)));
    DiskG2 {
        g2,
        g2_per_radius: g2 * c.r * c.r,
        pixels,
    }
}

/// The least contact G^2 along a disk's rim (sampled every 4 degrees, pixel frame): the floor
/// that image noise and the disk's gentlest fringes give every contact disc, to be taken off
/// a contact's G^2 before it is read as that contact's force.
pub fn rim_floor(plane: &[f32], w: usize, h: usize, c: &Centre) -> f64 {
    (0..90)
        .map(|k| contact_g2(plane, w, h, c, (4.0 * k as f64).to_radians()).g2)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_ramp_has_the_gradient_of_its_slope() {
        // I = s x: every stencil direction sees the slope's projection; the mean of the four
        // squared projections is s^2 (1 + 0 + 1/2 + 1/2) / 4 = s^2 / 2.
        let (w, h, s) = (20, 10, 0.03f32);
        let plane: Vec<f32> = (0..w * h).map(|k| s * (k % w) as f32).collect();
        let g = gradient_squared(&plane, w, 5, 5);
        assert!((g - (s as f64).powi(2) / 2.0).abs() < 1e-9, "{g}");
    }

    #[test]
    fn a_uniform_disk_has_no_gradient() {
        let plane = vec![0.7f32; 50 * 50];
        let c = Centre {
            x: 25.0,
            y: 25.0,
            r: 20.0,
            edge: false,
            id: None,
        };
        let d = disk_g2(&plane, 50, 50, &c);
        assert_eq!(d.g2, 0.0);
        assert!(d.pixels > 1000);
    }
}
