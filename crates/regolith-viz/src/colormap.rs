//! The colour scale of the force pictures: dark blue (weak) through cyan, green and yellow to
//! dark red (strong), piecewise linear between hand-picked stops, monotonic in lightness up to
//! yellow so that weak and strong grains stay apart in print.

use crate::canvas::Rgb;

const STOPS: [(f64, [f64; 3]); 7] = [
    (0.00, [40.0, 30.0, 110.0]),
    (0.15, [50.0, 90.0, 220.0]),
    (0.35, [30.0, 190.0, 220.0]),
    (0.55, [110.0, 220.0, 90.0]),
    (0.72, [245.0, 215.0, 40.0]),
    (0.87, [240.0, 110.0, 30.0]),
    (1.00, [150.0, 10.0, 20.0]),
];

/// Colour of `t` in [0, 1] (values outside are clamped; NaN gives the lowest colour).
pub fn colormap(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let mut k = 1;
    while k < STOPS.len() - 1 && STOPS[k].0 < t {
        k += 1;
    }
    let (t0, c0) = STOPS[k - 1];
    let (t1, c1) = STOPS[k];
    let u = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + u * (b - a)).round() as u8;
    Rgb(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_clamping() {
        assert_eq!(colormap(0.0), Rgb(40, 30, 110));
        assert_eq!(colormap(1.0), Rgb(150, 10, 20));
        assert_eq!(colormap(-3.0), colormap(0.0));
        assert_eq!(colormap(7.0), colormap(1.0));
        assert_eq!(colormap(f64::NAN), colormap(0.0));
        assert_eq!(colormap(0.35), Rgb(30, 190, 220));
    }
}
