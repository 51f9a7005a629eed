//! A body's outline cut into short straight elements, in the body's own frame: where each
//! element is, which way it faces and how long it is. RFT sums its element forces over them.
//!
//! Outlines are built from shapes (circles and polygons); a union of shapes keeps the pieces
//! of each shape's boundary that no other shape covers (a wheel's rim between its lugs, the
//! lugs' sides and tips).

/// One straight piece of an outline, in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    /// Midpoint [m] relative to the body's reference point, at body angle 0.
    pub local: [f64; 2],
    /// Outward unit normal at body angle 0.
    pub normal: [f64; 2],
    /// Length [m].
    pub length: f64,
    /// (cos 2 beta, sin 2 beta) of the element's angle at body angle 0.
    pub twice_beta: [f64; 2],
    /// Which shape of the union it came from (0: the first).
    pub part: usize,
}

impl Element {
    fn new(local: [f64; 2], normal: [f64; 2], length: f64, part: usize) -> Self {
        // The element lies along the normal turned by pi/2: 2 beta = 2 phi + pi.
        let phi = normal[1].atan2(normal[0]);
        let (s, c) = (2.0 * phi).sin_cos();
        Element {
            local,
            normal,
            length,
            twice_beta: [-c, -s],
            part,
        }
    }
}

/// A shape of an outline, in the body frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A circle: centre and radius [m].
    Circle([f64; 2], f64),
    /// A simple polygon: its corners in order (either sense) [m].
    Polygon(Vec<[f64; 2]>),
}

impl Shape {
    /// Whether `p` lies inside the shape, more than `tol` from its boundary (polygons: inside
    /// by the crossing rule, `tol` applied to the nearest edge).
    pub fn contains(&self, p: [f64; 2], tol: f64) -> bool {
        match self {
            Shape::Circle(c, r) => (p[0] - c[0]).hypot(p[1] - c[1]) < r - tol,
            Shape::Polygon(pts) => {
                let n = pts.len();
                let mut inside = false;
                let mut near = f64::INFINITY;
                for i in 0..n {
                    let (a, b) = (pts[i], pts[(i + 1) % n]);
                    if (a[1] > p[1]) != (b[1] > p[1]) {
                        let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                        if p[0] < x {
                            inside = !inside;
                        }
                    }
                    near = near.min(segment_distance(p, a, b));
                }
                inside && near > tol
            }
        }
    }

    /// The shape's boundary as elements no longer than `h` [m], normals outward.
    fn boundary(&self, h: f64, part: usize) -> Vec<Element> {
        match self {
            Shape::Circle(c, r) => {
                let n = ((std::f64::consts::TAU * r / h).ceil() as usize).max(8);
                let da = std::f64::consts::TAU / n as f64;
                (0..n)
                    .map(|k| {
                        let a = (k as f64 + 0.5) * da;
                        let u = [a.cos(), a.sin()];
                        // The chord's length, at the chord's midpoint.
                        let m = r * (0.5 * da).cos();
                        let chord = 2.0 * r * (0.5 * da).sin();
                        Element::new([c[0] + m * u[0], c[1] + m * u[1]], u, chord, part)
                    })
                    .collect()
            }
            Shape::Polygon(pts) => {
                let n = pts.len();
                let area2: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = (pts[i], pts[(i + 1) % n]);
                        a[0] * b[1] - b[0] * a[1]
                    })
                    .sum();
                let sense = if area2 >= 0.0 { 1.0 } else { -1.0 };
                let mut out = Vec::new();
                for i in 0..n {
                    let (a, b) = (pts[i], pts[(i + 1) % n]);
                    let d = [b[0] - a[0], b[1] - a[1]];
                    let len = d[0].hypot(d[1]);
                    if len == 0.0 {
                        continue;
                    }
                    let normal = [sense * d[1] / len, -sense * d[0] / len];
                    let k = ((len / h).ceil() as usize).max(1);
                    for j in 0..k {
                        let f = (j as f64 + 0.5) / k as f64;
                        let mid = [a[0] + f * d[0], a[1] + f * d[1]];
                        out.push(Element::new(mid, normal, len / k as f64, part));
                    }
                }
                out
            }
        }
    }
}

/// Distance from `p` to the segment `a b` [m].
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

/// A body's outline: its elements in the body frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outline {
    /// The elements.
    pub elements: Vec<Element>,
}

impl Outline {
    /// The outer boundary of the union of `shapes`, in elements no longer than `h` [m]:
    /// pieces of a shape's boundary inside another shape are left out.
    pub fn union(shapes: &[Shape], h: f64) -> Self {
        let tol = 1e-9 * h;
        let mut elements = Vec::new();
        for (i, s) in shapes.iter().enumerate() {
            for e in s.boundary(h, i) {
                let covered = shapes
                    .iter()
                    .enumerate()
                    .any(|(j, o)| j != i && o.contains(e.local, tol));
                if !covered {
                    elements.push(e);
                }
            }
        }
        Outline { elements }
    }

    /// One polygon.
    pub fn polygon(points: &[[f64; 2]], h: f64) -> Self {
        Outline::union(&[Shape::Polygon(points.to_vec())], h)
    }

    /// The seed's lugged wheel about its hub: a rim circle of `radius` and `lugs` rectangles
    /// `lug_length` long (radially, beyond the rim) and `lug_width` wide, the first along +x,
    /// as `regolith_testbeds::shapes::lugged_wheel` places their circles (and, as it does,
    /// none when they have no length or no width). Part 0 is the rim, parts 1.. the lugs.
    pub fn lugged_wheel(radius: f64, lugs: usize, lug_length: f64, lug_width: f64, h: f64) -> Self {
        let lugs = if lug_length > 0.0 && lug_width > 0.0 {
            lugs
        } else {
            0
        };
        let mut shapes = vec![Shape::Circle([0.0, 0.0], radius)];
        // Each lug reaches into the rim, so that its inner edge is covered.
        let inner = radius - lug_width.max(h);
        let outer = radius + lug_length;
        for k in 0..lugs {
            let a = std::f64::consts::TAU * k as f64 / lugs as f64;
            let (u, v) = ([a.cos(), a.sin()], [-a.sin(), a.cos()]);
            let at = |r: f64, t: f64| [r * u[0] + t * v[0], r * u[1] + t * v[1]];
            let w = 0.5 * lug_width;
            shapes.push(Shape::Polygon(vec![
                at(inner, -w),
                at(outer, -w),
                at(outer, w),
                at(inner, w),
            ]));
        }
        Outline::union(&shapes, h)
    }

    /// The outline turned counter-clockwise by `angle` [rad] about its origin.
    pub fn turned(&self, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        let turn = |v: [f64; 2]| [c * v[0] - s * v[1], s * v[0] + c * v[1]];
        let elements = self
            .elements
            .iter()
            .map(|e| Element::new(turn(e.local), turn(e.normal), e.length, e.part))
            .collect();
        Outline { elements }
    }

    /// Total length of the outline [m].
    pub fn perimeter(&self) -> f64 {
        self.elements.iter().map(|e| e.length).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turned_outline_is_the_outline_of_the_turned_shape() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        let a = 0.7f64;
        let (s, c) = a.sin_cos();
        let turned: Vec<[f64; 2]> = pts
            .iter()
            .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect();
        // An element length that divides no side, so that rounding cuts the sides alike.
        let want = Outline::polygon(&turned, 0.3);
        let got = Outline::polygon(&pts, 0.3).turned(a);
        assert_eq!(want.elements.len(), got.elements.len());
        for (w, g) in want.elements.iter().zip(&got.elements) {
            for k in 0..2 {
                assert!((w.local[k] - g.local[k]).abs() < 1e-12);
                assert!((w.normal[k] - g.normal[k]).abs() < 1e-12);
                assert!((w.twice_beta[k] - g.twice_beta[k]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn rectangle_outline_faces_out() {
        let o = Outline::polygon(&[[0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [2.0, 0.0]], 0.1);
        assert!((o.perimeter() - 6.0).abs() < 1e-12);
        for e in &o.elements {
            // The normal points away from the centre (1, 0.5).
            let d = [e.local[0] - 1.0, e.local[1] - 0.5];
            assert!(d[0] * e.normal[0] + d[1] * e.normal[1] > 0.0);
        }
        // Bottom edge: horizontal, so 2 beta = 0.
        let bottom = o.elements.iter().find(|e| e.normal[1] < -0.5).unwrap();
        assert!((bottom.twice_beta[0] - 1.0).abs() < 1e-12 && bottom.twice_beta[1].abs() < 1e-12);
        // Side edge: vertical, 2 beta = pi.
        let side = o.elements.iter().find(|e| e.normal[0] > 0.5).unwrap();
        assert!((side.twice_beta[0] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn wheel_keeps_rim_between_lugs_and_lug_faces() {
        let (r, lh, lw) = (0.1, 0.01, 0.005);
        let o = Outline::lugged_wheel(r, 18, lh, lw, 0.001);
        // Perimeter: the rim less the lugs' footprints, plus two sides and a tip per lug.
        let gap = 2.0 * (0.5 * lw / r).asin() * r;
        let expect = std::f64::consts::TAU * r - 18.0 * gap + 18.0 * (2.0 * lh + lw);
        assert!(
            (o.perimeter() - expect).abs() < 0.01 * expect,
            "{}",
            o.perimeter()
        );
        // No element faces the hub.
        for e in &o.elements {
            assert!(e.local[0] * e.normal[0] + e.local[1] * e.normal[1] > -1e-12 || e.part > 0);
            assert!(e.local[0].hypot(e.local[1]) >= r * 0.999);
        }
    }
}
