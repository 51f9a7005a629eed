//! The camera: what a circular polariscope filmed by a digital camera records of a scene of
//! loaded disks, walls and bodies.
//!
//! Each pixel is the mean of `supersample^2` samples. A sample inside a disk (the disk whose
//! power distance `|x - c|^2 - R^2` is least, so the thin lenses where DEM disks overlap are
//! split cleanly) takes the disk's fringe order from its Flamant field; a sample on a wall or
//! body is opaque; the rest is background. The mean is then blurred (Gaussian optics),
//! darkened towards the corners (vignetting), lit, given Gaussian noise from a seeded
//! counter-based generator (so that the picture does not depend on the thread count) and
//! quantised to 8 bits. Rows are rendered in bands in parallel; each band owns its pixels.

use crate::stress::{principal_difference, Field, Load};
use rayon::prelude::*;

/// A loaded disk.
#[derive(Clone, Debug, PartialEq)]
pub struct Disk {
    /// Centre \[m\].
    pub centre: [f64; 2],
    /// Radius \[m\].
    pub radius: f64,
    /// Its contact loads.
    pub loads: Vec<Load>,
}

/// What is in front of the camera.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Photoelastic disks.
    pub disks: Vec<Disk>,
    /// Opaque circles (the circles of walls and bodies): centre and radius \[m\].
    pub opaque_circles: Vec<([f64; 2], f64)>,
    /// The circles of each rigid body (indices into `opaque_circles`): a body whose circles
    /// line its outline (the pendulum's bar, the wheel's rim) is drawn filled.
    pub bodies: Vec<Vec<usize>>,
    /// Opaque strips (analytic walls): ends \[m\] and half-thickness \[m\].
    pub opaque_strips: Vec<([f64; 2], [f64; 2], f64)>,
}

/// The part of the plane the picture shows and its resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Physical position of the picture's top-left corner \[m\].
    pub top_left: [f64; 2],
    /// Pixels per metre.
    pub px_per_m: f64,
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
}

impl View {
    /// The view of `bounds` (`[x0, x1, y0, y1]` \[m\]) at `px_per_m`.
    pub fn of_bounds(bounds: [f64; 4], px_per_m: f64) -> View {
        let width = ((bounds[1] - bounds[0]) * px_per_m).ceil().max(1.0) as u32;
        let height = ((bounds[3] - bounds[2]) * px_per_m).ceil().max(1.0) as u32;
        View {
            top_left: [bounds[0], bounds[3]],
            px_per_m,
            width,
            height,
        }
    }

    /// Pixel coordinates (column, row; continuous, row down) of a physical point.
    pub fn to_px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            (p[0] - self.top_left[0]) * self.px_per_m,
            (self.top_left[1] - p[1]) * self.px_per_m,
        ]
    }

    /// The physical point at continuous pixel coordinates.
    pub fn to_m(&self, px: [f64; 2]) -> [f64; 2] {
        [
            self.top_left[0] + px[0] / self.px_per_m,
            self.top_left[1] - px[1] / self.px_per_m,
        ]
    }
}

/// How the light is split into channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Colour {
    /// One grey channel: the fringes.
    Mono,
    /// The seed's and PEGS's set-up: red shows the disks in transmitted light (no fringes),
    /// green carries the fringes, blue is dark.
    RedGreen,
    /// White light: each channel shows fringes with its own fringe value.
    White,
}

impl Colour {
    /// Keywords (`photoelastic.colour`), in the order messages list them.
    pub const NAMES: [&'static str; 3] = regolith_formats::photoelastic::COLOUR_NAMES;

    /// Colour mode by keyword.
    pub fn from_name(s: &str) -> Option<Colour> {
        match s {
            "mono" => Some(Colour::Mono),
            "red_green" => Some(Colour::RedGreen),
            "white" => Some(Colour::White),
            _ => None,
        }
    }

    /// Its keyword.
    pub fn name(self) -> &'static str {
        match self {
            Colour::Mono => "mono",
            Colour::RedGreen => "red_green",
            Colour::White => "white",
        }
    }

    /// Channels of its pictures.
    pub fn channels(self) -> usize {
        match self {
            Colour::Mono => 1,
            _ => 3,
        }
    }
}

/// The polariscope and the material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Optics {
    /// Fringe value per channel (red, green, blue) [N/m per fringe]; mono and red-green use
    /// green's.
    pub fsigma: [f64; 3],
    /// Dark or bright field.
    pub field: Field,
    /// Channel split.
    pub colour: Colour,
}

/// The camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Samples per pixel along each axis.
    pub supersample: u32,
    /// Gaussian blur, standard deviation \[px\] (0: none).
    pub blur_px: f64,
    /// Fraction of the light lost in the corners (0: none); it falls with the squared
    /// distance from the centre.
    pub vignetting: f64,
    /// Standard deviation of the Gaussian noise, as a fraction of full scale.
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Light level of a fully transmitting pixel, as a fraction of full scale.
    pub light: f64,
    /// Level of the background (no disk) in the transmitted-light channel of red-green
    /// pictures, as a fraction of full scale.
    pub background: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            supersample: 2,
            blur_px: 0.0,
            vignetting: 0.0,
            noise: 0.0,
            seed: 1,
            light: 1.0,
            background: 0.0,
        }
    }
}

/// A picture: `channels` interleaved values per pixel, rows top to bottom, 0..1 before
/// quantisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// 1 (grey) or 3 (RGB).
    pub channels: usize,
    /// The values.
    pub data: Vec<f32>,
}

impl Picture {
    /// The 8-bit values (rounded, clamped).
    pub fn to_u8(&self) -> Vec<u8> {
        self.data
            .iter()
            .map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
            .collect()
    }

    /// The value of channel `c` at column `x`, row `y`.
    pub fn at(&self, x: u32, y: u32, c: usize) -> f32 {
        self.data[(y as usize * self.width as usize + x as usize) * self.channels + c]
    }
}

/// What one sample shows.
#[derive(Clone, Copy)]
enum Sample {
    Background,
    Opaque,
    /// Inside a disk, with its power distance and fringe order (green's fringe value).
    Disk(f32, f32),
}

/// Pixel rows per band of parallel work.
const BAND: usize = 8;

/// Renders `scene` as `camera` sees it through `optics` in `view`. The same inputs give the
/// same picture at any thread count.
pub fn render(scene: &Scene, view: &View, optics: &Optics, camera: &Camera) -> Picture {
    let ss = camera.supersample.max(1) as usize;
    let (w, h) = (view.width as usize, view.height as usize);
    let channels = optics.colour.channels();
    let mut data = vec![0f32; w * h * channels];
    let fs_ref = optics.fsigma[1];
    // Fringe value of each channel over green's: the order in channel c is N_ref * ratio[c].
    let ratio = optics.fsigma.map(|f| fs_ref / f);
    let filled = body_interiors(scene, view);
    data.par_chunks_mut(BAND * w * channels)
        .enumerate()
        .for_each(|(band, out)| {
            let rows = out.len() / (w * channels);
            let mut samples = sample_band(scene, view, ss, band * BAND, rows, fs_ref);
            if let Some(filled) = &filled {
                for row in 0..rows {
                    let line = &filled[(band * BAND + row) * w..(band * BAND + row + 1) * w];
                    for (col, _) in line.iter().enumerate().filter(|(_, f)| **f) {
                        for sy in 0..ss {
                            let at = (row * ss + sy) * w * ss + col * ss;
                            samples[at..at + ss].fill(Sample::Opaque);
                        }
                    }
                }
            }
            resolve_band(&samples, out, w, rows, ss, optics, camera, ratio);
        });
    let mut pic = Picture {
        width: view.width,
        height: view.height,
        channels,
        data,
    };
    if camera.blur_px > 0.0 {
        blur(&mut pic, camera.blur_px);
    }
    finish(&mut pic, camera);
    pic
}

/// Pixels enclosed by the circles of a single body (its interior: the circles line only its
/// outline), found by flooding each body's bounding box from its border; `None` without
/// enclosed pixels.
fn body_interiors(scene: &Scene, view: &View) -> Option<Vec<bool>> {
    let (w, h) = (view.width as usize, view.height as usize);
    let mut filled: Option<Vec<bool>> = None;
    for body in &scene.bodies {
        let circles: Vec<([f64; 2], f64)> = body
            .iter()
            .filter_map(|&k| scene.opaque_circles.get(k).copied())
            .map(|(c, r)| (view.to_px(c), r * view.px_per_m))
            .collect();
        if circles.len() < 3 {
            continue;
        }
        let lo_x = circles
            .iter()
            .map(|(c, r)| c[0] - r)
            .fold(f64::MAX, f64::min);
        let hi_x = circles
            .iter()
            .map(|(c, r)| c[0] + r)
            .fold(f64::MIN, f64::max);
        let lo_y = circles
            .iter()
            .map(|(c, r)| c[1] - r)
            .fold(f64::MAX, f64::min);
        let hi_y = circles
            .iter()
            .map(|(c, r)| c[1] + r)
            .fold(f64::MIN, f64::max);
        // Widen the circles by half the largest gap between neighbours along the outline, so
        // that the outline closes.
        let mut gap = 0.0f64;
        for (k, (c, r)) in circles.iter().enumerate() {
            let nearest = circles
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, (d, q))| (c[0] - d[0]).hypot(c[1] - d[1]) - r - q)
                .fold(f64::MAX, f64::min);
            gap = gap.max(nearest);
        }
        let grow = (0.5 * gap + 0.75).max(0.75);
        // The whole body's box, one pixel wider on each side (not clipped to the picture: a
        // body that leaves the picture is still closed).
        let x0 = (lo_x - grow).floor() as i64 - 1;
        let y0 = (lo_y - grow).floor() as i64 - 1;
        let (bw, bh) = (
            ((hi_x + grow).ceil() as i64 + 1 - x0) as usize,
            ((hi_y + grow).ceil() as i64 + 1 - y0) as usize,
        );
        if bw * bh > 4 * w * h + 1_000_000 {
            // A body far larger than the picture (a wall): not filled.
            continue;
        }
        let mut wall = vec![false; bw * bh];
        for (c, r) in &circles {
            let reach = r + grow;
            let (cx0, cx1) = ((c[0] - reach).floor() as i64, (c[0] + reach).ceil() as i64);
            let (cy0, cy1) = ((c[1] - reach).floor() as i64, (c[1] + reach).ceil() as i64);
            for y in cy0.max(y0)..cy1.min(y0 + bh as i64) {
                for x in cx0.max(x0)..cx1.min(x0 + bw as i64) {
                    let (dx, dy) = (x as f64 + 0.5 - c[0], y as f64 + 0.5 - c[1]);
                    if dx * dx + dy * dy <= reach * reach {
                        wall[(y - y0) as usize * bw + (x - x0) as usize] = true;
                    }
                }
            }
        }
        let mut outside = vec![false; bw * bh];
        let mut stack: Vec<usize> = (0..bw)
            .flat_map(|x| [x, (bh - 1) * bw + x])
            .chain((0..bh).flat_map(|y| [y * bw, y * bw + bw - 1]))
            .filter(|&k| !wall[k])
            .collect();
        for &k in &stack {
            outside[k] = true;
        }
        while let Some(k) = stack.pop() {
            let (x, y) = (k % bw, k / bw);
            let mut visit = |n: usize| {
                if !wall[n] && !outside[n] {
                    outside[n] = true;
                    stack.push(n);
                }
            };
            if x > 0 {
                visit(k - 1);
            }
            if x + 1 < bw {
                visit(k + 1);
            }
            if y > 0 {
                visit(k - bw);
            }
            if y + 1 < bh {
                visit(k + bw);
            }
        }
        for y in 0..bh {
            let py = y as i64 + y0;
            for x in 0..bw {
                let px = x as i64 + x0;
                let k = y * bw + x;
                let inside = px >= 0 && py >= 0 && (px as usize) < w && (py as usize) < h;
                // The interior and the widened outline: the gaps between circles close too.
                if inside && !outside[k] {
                    filled.get_or_insert_with(|| vec![false; w * h])
                        [py as usize * w + px as usize] = true;
                }
            }
        }
    }
    filled
}

/// The samples of pixel rows `row0 .. row0 + rows`, `ss` per pixel along each axis.
fn sample_band(
    scene: &Scene,
    view: &View,
    ss: usize,
    row0: usize,
    rows: usize,
    fs_ref: f64,
) -> Vec<Sample> {
    let (sw, sh) = (view.width as usize * ss, rows * ss);
    let mut samples = vec![Sample::Background; sw * sh];
    let step = 1.0 / (view.px_per_m * ss as f64);
    // Physical x of sample column 0 and y of sample row 0 (sample centres).
    let x0 = view.top_left[0] + 0.5 * step;
    let y0 = view.top_left[1] - (row0 * ss) as f64 * step - 0.5 * step;
    let col_of = |x: f64| (x - x0) / step;
    let row_of = |y: f64| (y0 - y) / step;
    let span = |lo: f64, hi: f64, n: usize| -> Option<(usize, usize)> {
        let a = lo.ceil().max(0.0);
        let b = hi.floor().min(n as f64 - 1.0);
        (a <= b).then_some((a as usize, b as usize))
    };
    let mut ordered: Vec<[f64; 4]> = Vec::new();
    for d in &scene.disks {
        let r = d.radius;
        let (Some((c0, c1)), Some((r0, r1))) = (
            span(col_of(d.centre[0] - r), col_of(d.centre[0] + r), sw),
            span(row_of(d.centre[1] + r), row_of(d.centre[1] - r), sh),
        ) else {
            continue;
        };
        // The loads as flat arrays for the inner loop.
        ordered.clear();
        ordered.extend(
            d.loads
                .iter()
                .map(|l| [l.point[0], l.point[1], l.force[0], l.force[1]]),
        );
        let r2 = r * r;
        for row in r0..=r1 {
            let y = y0 - row as f64 * step;
            let dy = y - d.centre[1];
            for col in c0..=c1 {
                let x = x0 + col as f64 * step;
                let dx = x - d.centre[0];
                let power = dx * dx + dy * dy - r2;
                if power >= 0.0 {
                    continue;
                }
                let slot = &mut samples[row * sw + col];
                if let Sample::Disk(p, _) = *slot {
                    if (p as f64) <= power {
                        continue;
                    }
                }
                let order = order_at(&ordered, x, y, fs_ref);
                *slot = Sample::Disk(power as f32, order as f32);
            }
        }
    }
    for &(c, r) in &scene.opaque_circles {
        let (Some((c0, c1)), Some((r0, r1))) = (
            span(col_of(c[0] - r), col_of(c[0] + r), sw),
            span(row_of(c[1] + r), row_of(c[1] - r), sh),
        ) else {
            continue;
        };
        for row in r0..=r1 {
            let dy = y0 - row as f64 * step - c[1];
            for col in c0..=c1 {
                let dx = x0 + col as f64 * step - c[0];
                if dx * dx + dy * dy < r * r {
                    samples[row * sw + col] = Sample::Opaque;
                }
            }
        }
    }
    for &(a, b, half) in &scene.opaque_strips {
        let (lo_x, hi_x) = (a[0].min(b[0]) - half, a[0].max(b[0]) + half);
        let (lo_y, hi_y) = (a[1].min(b[1]) - half, a[1].max(b[1]) + half);
        let (Some((c0, c1)), Some((r0, r1))) = (
            span(col_of(lo_x), col_of(hi_x), sw),
            span(row_of(hi_y), row_of(lo_y), sh),
        ) else {
            continue;
        };
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len2 = (ex * ex + ey * ey).max(1e-300);
        for row in r0..=r1 {
            let y = y0 - row as f64 * step;
            for col in c0..=c1 {
                let x = x0 + col as f64 * step;
                let t = (((x - a[0]) * ex + (y - a[1]) * ey) / len2).clamp(0.0, 1.0);
                let (px, py) = (a[0] + t * ex - x, a[1] + t * ey - y);
                if px * px + py * py <= half * half {
                    samples[row * sw + col] = Sample::Opaque;
                }
            }
        }
    }
    samples
}

/// Fringe order at (x, y) of the loads `[px, py, fx, fy]`.
#[inline]
fn order_at(loads: &[[f64; 4]], x: f64, y: f64, fsigma: f64) -> f64 {
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for l in loads {
        let rx = x - l[0];
        let ry = y - l[1];
        let r2 = rx * rx + ry * ry;
        let k = (l[2] * rx + l[3] * ry) / (r2 * r2);
        sxx += k * rx * rx;
        syy += k * ry * ry;
        sxy += k * rx * ry;
    }
    // The common factor -2/pi of the Flamant field, once.
    let scale = 2.0 / std::f64::consts::PI;
    scale * principal_difference([sxx, syy, sxy]) / fsigma
}

/// Averages the samples of a band into its pixels.
#[allow(clippy::too_many_arguments)]
fn resolve_band(
    samples: &[Sample],
    out: &mut [f32],
    w: usize,
    rows: usize,
    ss: usize,
    optics: &Optics,
    camera: &Camera,
    ratio: [f64; 3],
) {
    let sw = w * ss;
    let channels = optics.colour.channels();
    // Between the disks there is no birefringent material: order 0.
    let bg_fringe = optics.field.intensity(0.0);
    let norm = 1.0 / (ss * ss) as f64;
    for row in 0..rows {
        for col in 0..w {
            let mut acc = [0.0f64; 3];
            for sy in 0..ss {
                let base = (row * ss + sy) * sw + col * ss;
                for s in &samples[base..base + ss] {
                    match *s {
                        Sample::Background => match optics.colour {
                            Colour::Mono => acc[0] += bg_fringe,
                            Colour::RedGreen => {
                                acc[0] += camera.background;
                                acc[1] += bg_fringe;
                            }
                            Colour::White => acc.iter_mut().for_each(|a| *a += bg_fringe),
                        },
                        Sample::Opaque => {}
                        Sample::Disk(_, order) => match optics.colour {
                            Colour::Mono => acc[0] += optics.field.intensity(order as f64),
                            Colour::RedGreen => {
                                acc[0] += 1.0;
                                acc[1] += optics.field.intensity(order as f64);
                            }
                            Colour::White => {
                                for (c, a) in acc.iter_mut().enumerate() {
                                    *a += optics.field.intensity(order as f64 * ratio[c]);
                                }
                            }
                        },
                    }
                }
            }
            let px = &mut out[(row * w + col) * channels..(row * w + col + 1) * channels];
            for (c, v) in px.iter_mut().enumerate() {
                *v = (acc[c] * norm) as f32;
            }
        }
    }
}

/// Separable Gaussian blur of every channel, edges clamped.
fn blur(pic: &mut Picture, sigma: f64) {
    let radius = (3.0 * sigma).ceil() as isize;
    let kernel: Vec<f32> = {
        let k: Vec<f64> = (-radius..=radius)
            .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
            .collect();
        let sum: f64 = k.iter().sum();
        k.iter().map(|v| (v / sum) as f32).collect()
    };
    let (w, h, ch) = (pic.width as usize, pic.height as usize, pic.channels);
    let pass = |src: &[f32], dst: &mut [f32], along_x: bool| {
        dst.par_chunks_mut(w * ch).enumerate().for_each(|(y, row)| {
            for x in 0..w {
                for c in 0..ch {
                    let mut s = 0.0f32;
                    for (k, wgt) in kernel.iter().enumerate() {
                        let o = k as isize - radius;
                        let (xx, yy) = if along_x {
                            ((x as isize + o).clamp(0, w as isize - 1) as usize, y)
                        } else {
                            (x, (y as isize + o).clamp(0, h as isize - 1) as usize)
                        };
                        s += wgt * src[(yy * w + xx) * ch + c];
                    }
                    row[x * ch + c] = s;
                }
            }
        });
    };
    let mut tmp = vec![0f32; pic.data.len()];
    pass(&pic.data, &mut tmp, true);
    pass(&tmp, &mut pic.data, false);
}

/// Vignetting, light level and noise, in place.
fn finish(pic: &mut Picture, camera: &Camera) {
    let (w, h, ch) = (pic.width as usize, pic.height as usize, pic.channels);
    let (cx, cy) = (0.5 * w as f64, 0.5 * h as f64);
    let corner2 = cx * cx + cy * cy;
    pic.data
        .par_chunks_mut(w * ch)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                let shade =
                    camera.light * (1.0 - camera.vignetting * (dx * dx + dy * dy) / corner2);
                for c in 0..ch {
                    let v = &mut row[x * ch + c];
                    let mut value = *v as f64 * shade;
                    if camera.noise > 0.0 {
                        let index = ((y * w + x) * ch + c) as u64;
                        value += camera.noise * normal(camera.seed, index);
                    }
                    *v = value as f32;
                }
            }
        });
}

/// A standard normal deviate that depends only on `seed` and `index` (SplitMix64 hashes and
/// Box-Muller), so noise is the same at any thread count.
pub fn normal(seed: u64, index: u64) -> f64 {
    let u1 = uniform(hash(seed ^ hash(2 * index)));
    let u2 = uniform(hash(seed ^ hash(2 * index + 1)));
    (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn hash(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform(z: u64) -> f64 {
    (z >> 11) as f64 / (1u64 << 53) as f64
}
