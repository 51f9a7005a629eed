//! Rigid bodies given as a polygon outline (custom legs, bars, wheels of any shape): the outline
//! is lined with overlapping circles along its boundary, and the body's mass, centroid and
//! moment of inertia are those of the polygon's area (times thickness and density), not of the
//! circles.
//!
//! Geometry of the lining, for circles of radius `rc` and a tolerance `tol`:
//! - centres lie on the outline offset inwards by `rc - 0.8 tol` (every edge moved along its
//!   inward normal, neighbouring offset edges meeting at mitred vertices), so the circles stand
//!   0.8 `tol` proud of each edge;
//! - along every offset edge, including its ends, centres are spaced by at most `rc` (the
//!   circles overlap by half or more), so the lining is closed: no grain can pass between two
//!   neighbours and get inside the hollow body;
//! - `rc` starts at the requested radius and shrinks by 10% until [`coverage`] confirms that no
//!   point of the outline is farther than `tol` from a circle (sharp convex corners need smaller
//!   circles: a corner of interior angle `a` leaves a gap `(rc - 0.8 tol) / sin(a/2) - rc`) and
//!   that no circle reaches farther than `tol` outside the polygon.
//!
//! A self-intersecting outline is refused, naming the two offending edges (edge `k` runs from
//! vertex `k` to vertex `k + 1`, the last back to vertex 0).

use crate::params::ParamError;
use regolith_engine::bodies::{Body, BodyCircle};

/// Default tolerance of the lining \[m\] (the lugged wheel's, [`crate::shapes::LUG_TOLERANCE`]).
pub const DEFAULT_TOLERANCE: f64 = 5e-4;

/// Area, centroid and polar second moment of area of a simple polygon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaProperties {
    /// Area [m^2] (positive whatever the vertex order).
    pub area: f64,
    /// Centroid \[m\].
    pub centroid: [f64; 2],
    /// Polar second moment of area about the centroid, integral of |x - c|^2 dA [m^4].
    pub polar_moment: f64,
}

/// Area properties of the polygon `outline` (either orientation) by the shoelace formulas.
pub fn area_properties(outline: &[[f64; 2]]) -> AreaProperties {
    let n = outline.len();
    if n < 3 {
        return AreaProperties {
            area: 0.0,
            centroid: outline.first().copied().unwrap_or([0.0; 2]),
            polar_moment: 0.0,
        };
    }
    // Relative to the first vertex, for round-off.
    let o = outline[0];
    let (mut a2, mut cx, mut cy, mut ixx, mut iyy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let p = [outline[k][0] - o[0], outline[k][1] - o[1]];
        let q = [
            outline[(k + 1) % n][0] - o[0],
            outline[(k + 1) % n][1] - o[1],
        ];
        let cr = p[0] * q[1] - q[0] * p[1];
        a2 += cr;
        cx += (p[0] + q[0]) * cr;
        cy += (p[1] + q[1]) * cr;
        ixx += (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) * cr;
        iyy += (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) * cr;
    }
    let area = 0.5 * a2;
    let c = [cx / (3.0 * a2), cy / (3.0 * a2)];
    let j_origin = (ixx + iyy) / 12.0;
    let j = j_origin - area * (c[0] * c[0] + c[1] * c[1]);
    AreaProperties {
        area: area.abs(),
        centroid: [c[0] + o[0], c[1] + o[1]],
        polar_moment: j.abs(),
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn norm(a: [f64; 2]) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// Whether the closed segments `a`-`b` and `c`-`d` share a point; returns one.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<[f64; 2]> {
    let r = sub(b, a);
    let s = sub(d, c);
    let den = cross(r, s);
    let scale = norm(r).max(norm(s)).max(1e-300);
    let eps = 1e-12 * scale * scale;
    let ca = sub(c, a);
    if den.abs() > eps {
        let t = cross(ca, s) / den;
        let u = cross(ca, r) / den;
        let e = 1e-12;
        if (-e..=1.0 + e).contains(&t) && (-e..=1.0 + e).contains(&u) {
            return Some([a[0] + t * r[0], a[1] + t * r[1]]);
        }
        return None;
    }
    // Parallel: do they lie on one line and overlap?
    if cross(ca, r).abs() > eps {
        return None;
    }
    let rr = r[0] * r[0] + r[1] * r[1];
    if rr == 0.0 {
        return None;
    }
    let t0 = (ca[0] * r[0] + ca[1] * r[1]) / rr;
    let t1 = t0 + (s[0] * r[0] + s[1] * r[1]) / rr;
    let (lo, hi) = (t0.min(t1), t0.max(t1));
    if hi < 0.0 || lo > 1.0 {
        return None;
    }
    let t = lo.max(0.0);
    Some([a[0] + t * r[0], a[1] + t * r[1]])
}

/// Checks that `outline` is a simple polygon: at least 3 vertices, finite coordinates, no
/// zero-length edge, non-adjacent edges that never meet, adjacent edges that do not fold back
/// onto each other, non-zero area. Errors name `key` (e.g. `bodies[0].polygon`) and, for an
/// intersection, the two edges and where they meet.
pub fn check_simple(key: &str, outline: &[[f64; 2]]) -> Result<(), ParamError> {
    let n = outline.len();
    if n < 3 {
        return Err(ParamError::new(
            key,
            format!("{n} vertices"),
            "a polygon needs at least 3 vertices [x, y]",
        ));
    }
    for (k, p) in outline.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() {
            return Err(ParamError::new(
                &format!("{key}[{k}]"),
                format!("[{}, {}]", p[0], p[1]),
                "vertex coordinates must be finite",
            ));
        }
    }
    let edge = |k: usize| (outline[k], outline[(k + 1) % n]);
    for k in 0..n {
        let (a, b) = edge(k);
        if norm(sub(b, a)) == 0.0 {
            return Err(ParamError::new(
                key,
                format!(
                    "vertices {k} and {} both at [{}, {}]",
                    (k + 1) % n,
                    a[0],
                    a[1]
                ),
                format!("edge {k} has zero length; remove the repeated vertex"),
            ));
        }
    }
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            let (a, b) = edge(i);
            let (c, d) = edge(j);
            if adjacent {
                // They share one vertex; they may only meet there, unless they fold back.
                let (shared, pi, pj) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                let (u, v) = (sub(pi, shared), sub(pj, shared));
                let folded = cross(u, v).abs() <= 1e-12 * norm(u) * norm(v)
                    && u[0] * v[0] + u[1] * v[1] > 0.0;
                if folded {
                    return Err(self_intersection(key, i, j, n, shared));
                }
                continue;
            }
            if let Some(p) = segments_meet(a, b, c, d) {
                return Err(self_intersection(key, i, j, n, p));
            }
        }
    }
    if area_properties(outline).area <= 0.0 {
        return Err(ParamError::new(
            key,
            "zero area",
            "the outline encloses no area",
        ));
    }
    Ok(())
}

fn self_intersection(key: &str, i: usize, j: usize, n: usize, p: [f64; 2]) -> ParamError {
    ParamError::new(
        key,
        format!(
            "edges {i} (vertex {i} -> {}) and {j} (vertex {j} -> {}) meet at [{:.6}, {:.6}]",
            (i + 1) % n,
            (j + 1) % n,
            p[0],
            p[1]
        ),
        "the outline self-intersects; give a simple polygon whose edges meet only at \
         their shared vertices",
    )
}

/// Whether `p` lies inside the polygon (even-odd rule).
pub fn contains(outline: &[[f64; 2]], p: [f64; 2]) -> bool {
    let n = outline.len();
    let mut inside = false;
    for k in 0..n {
        let a = outline[k];
        let b = outline[(k + 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the polygon's boundary \[m\].
pub fn boundary_distance(outline: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let n = outline.len();
    (0..n)
        .map(|k| {
            let a = outline[k];
            let b = outline[(k + 1) % n];
            let ab = sub(b, a);
            let l2 = ab[0] * ab[0] + ab[1] * ab[1];
            let s = if l2 > 0.0 {
                (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            norm(sub(p, [a[0] + s * ab[0], a[1] + s * ab[1]]))
        })
        .fold(f64::INFINITY, f64::min)
}

/// How well circles (centres in the outline's frame) line the polygon: (largest distance from
/// a point of the outline to the nearest circle, 0 inside one; largest distance from a point of
/// a circle outside the polygon to the polygon) \[m\]. The outline is sampled every quarter of
/// `tol` (at least 8 points an edge), each circle at 90 points of its boundary.
pub fn coverage(circles: &[BodyCircle], outline: &[[f64; 2]], tol: f64) -> (f64, f64) {
    let n = outline.len();
    let rims = RimIndex::new(circles);
    let mut gap = 0.0f64;
    for k in 0..n {
        let a = outline[k];
        let b = outline[(k + 1) % n];
        let len = norm(sub(b, a));
        let m = ((len / (0.25 * tol)).ceil() as usize).max(8);
        for q in 0..m {
            let s = q as f64 / m as f64;
            let p = [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
            gap = gap.max(rims.nearest(p).max(0.0));
        }
    }
    let mut over = 0.0f64;
    for c in circles {
        for q in 0..90 {
            let th = 2.0 * std::f64::consts::PI * q as f64 / 90.0;
            let p = [
                c.local[0] + c.radius * th.cos(),
                c.local[1] + c.radius * th.sin(),
            ];
            if !contains(outline, p) {
                over = over.max(boundary_distance(outline, p));
            }
        }
    }
    (gap, over)
}

/// Circles bucketed on a square grid, so that the distance from a point to the nearest rim
/// looks at the circles near the point, not at all of them: a long link's outline has as many
/// sample points as circles per length, and a scan of every circle for each point took minutes.
struct RimIndex<'a> {
    circles: &'a [BodyCircle],
    /// Side of a cell [m].
    cell: f64,
    /// Largest radius [m].
    rmax: f64,
    /// Circles by cell.
    cells: std::collections::HashMap<(i64, i64), Vec<usize>>,
    /// Lowest and highest cell indices along x and y.
    span: [[i64; 2]; 2],
}

impl<'a> RimIndex<'a> {
    fn new(circles: &'a [BodyCircle]) -> Self {
        let rmax = circles.iter().map(|c| c.radius).fold(0.0f64, f64::max);
        let mut index = RimIndex {
            circles,
            cell: if rmax > 0.0 { 2.0 * rmax } else { 1.0 },
            rmax,
            cells: Default::default(),
            span: [[i64::MAX, i64::MIN]; 2],
        };
        for (k, c) in circles.iter().enumerate() {
            let at = index.cell_of(c.local);
            for (s, v) in index.span.iter_mut().zip([at.0, at.1]) {
                *s = [s[0].min(v), s[1].max(v)];
            }
            index.cells.entry(at).or_default().push(k);
        }
        index
    }

    fn cell_of(&self, p: [f64; 2]) -> (i64, i64) {
        let f = |x: f64| (x / self.cell).floor() as i64;
        (f(p[0]), f(p[1]))
    }

    /// Smallest `|p - centre| - radius` over the circles (infinite without circles): the same
    /// minimum as a scan of every circle, taken over rings of cells around `p`'s cell until no
    /// farther ring can hold a nearer rim; a scan of every circle where the rings would visit
    /// more cells than there are circles (a point far from all of them).
    fn nearest(&self, p: [f64; 2]) -> f64 {
        let scan = || {
            self.circles
                .iter()
                .map(|c| norm(sub(p, c.local)) - c.radius)
                .fold(f64::INFINITY, f64::min)
        };
        let (cx, cy) = self.cell_of(p);
        let [[x0, x1], [y0, y1]] = self.span;
        let reach = [cx.saturating_sub(x0), x1.saturating_sub(cx)]
            .into_iter()
            .chain([cy.saturating_sub(y0), y1.saturating_sub(cy)])
            .fold(0i64, |a, d| a.max(d.saturating_abs()));
        let mut best = f64::INFINITY;
        let mut visited = 0usize;
        for ring in 0..=reach {
            // A circle centred in ring `ring` is at least `ring - 1` cells from `p`.
            if (ring - 1) as f64 * self.cell - self.rmax > best {
                return best;
            }
            visited += (8 * ring).max(1) as usize;
            if visited > self.circles.len() {
                return scan();
            }
            for at in ring_cells(cx, cy, ring) {
                for &k in self.cells.get(&at).into_iter().flatten() {
                    let c = &self.circles[k];
                    best = best.min(norm(sub(p, c.local)) - c.radius);
                }
            }
        }
        best
    }
}

/// The cells at Chebyshev distance `ring` from cell `(cx, cy)`, each once.
fn ring_cells(cx: i64, cy: i64, ring: i64) -> impl Iterator<Item = (i64, i64)> {
    let at = move |i: i64, j: i64| (cx.wrapping_add(i), cy.wrapping_add(j));
    let side = (-ring..=ring).flat_map(move |d| [at(d, -ring), at(d, ring)]);
    let ends = (1 - ring..ring).flat_map(move |d| [at(-ring, d), at(ring, d)]);
    let all: Vec<(i64, i64)> = if ring == 0 {
        vec![(cx, cy)]
    } else {
        side.chain(ends).collect()
    };
    all.into_iter()
}

/// The outline in counter-clockwise order.
fn counter_clockwise(outline: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let n = outline.len();
    let a2: f64 = (0..n)
        .map(|k| cross(outline[k], outline[(k + 1) % n]))
        .sum();
    let mut v = outline.to_vec();
    if a2 < 0.0 {
        v.reverse();
    }
    v
}

/// Circles of radius `rc` lining the counter-clockwise outline `ccw` at depth `depth` inside
/// it; `None` when the offset outline turns inside out (a part thinner than 2 `depth`).
fn lining(ccw: &[[f64; 2]], rc: f64, depth: f64) -> Option<Vec<BodyCircle>> {
    let n = ccw.len();
    let normal = |k: usize| {
        let d = sub(ccw[(k + 1) % n], ccw[k]);
        let l = norm(d);
        [-d[1] / l, d[0] / l]
    };
    // Offset vertex k: where the offset lines of edges k-1 and k meet.
    let inset: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let na = normal((k + n - 1) % n);
            let nb = normal(k);
            let den = 1.0 + na[0] * nb[0] + na[1] * nb[1];
            let den = den.max(1e-6);
            [
                ccw[k][0] + depth * (na[0] + nb[0]) / den,
                ccw[k][1] + depth * (na[1] + nb[1]) / den,
            ]
        })
        .collect();
    let mut out = Vec::new();
    for k in 0..n {
        let (p, q) = (inset[k], inset[(k + 1) % n]);
        let d = sub(q, p);
        let e = sub(ccw[(k + 1) % n], ccw[k]);
        if d[0] * e[0] + d[1] * e[1] <= 0.0 {
            return None;
        }
        let m = ((norm(d) / rc).ceil() as usize).max(1);
        for s in 0..m {
            let t = s as f64 / m as f64;
            out.push(BodyCircle {
                local: [p[0] + t * d[0], p[1] + t * d[1]],
                radius: rc,
            });
        }
    }
    Some(out)
}

/// Circles lining `outline` (see the module notes), in the outline's frame, with radius at most
/// `max_radius`, every point of the outline within `tol` of a circle and no circle more than
/// `tol` outside. Checks the outline first ([`check_simple`]); errors name `key`.
pub fn line_outline(
    key: &str,
    outline: &[[f64; 2]],
    max_radius: f64,
    tol: f64,
) -> Result<Vec<BodyCircle>, ParamError> {
    check_simple(key, outline)?;
    if !(max_radius.is_finite() && max_radius > 0.0) {
        return Err(ParamError::new(
            &format!("{key}.circle_radius"),
            max_radius,
            "allowed: > 0",
        ));
    }
    if !(tol.is_finite() && tol > 0.0) {
        return Err(ParamError::new(
            &format!("{key}.tolerance"),
            tol,
            "allowed: > 0",
        ));
    }
    let ccw = counter_clockwise(outline);
    let mut rc = max_radius;
    let floor = 0.05 * max_radius;
    while rc >= floor {
        let depth = (rc - 0.8 * tol).max(0.5 * rc);
        if let Some(c) = lining(&ccw, rc, depth) {
            let (gap, over) = coverage(&c, &ccw, tol);
            if gap <= tol && over <= tol {
                return Ok(c);
            }
        }
        rc *= 0.9;
    }
    Err(ParamError::new(
        key,
        format!("{n} vertices", n = outline.len()),
        format!(
            "has a corner too sharp or a part too thin to line with circles of radius >= \
             {floor:.3e} m within {tol:.1e} m; widen it or raise the tolerance"
        ),
    ))
}

/// A rigid body built from a polygon outline.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonBody {
    /// The body: centre of mass at the polygon's centroid, circles about it, mass and inertia
    /// of the polygon's area, every degree of freedom free (set `motion` as needed).
    pub body: Body,
    /// Area properties of the outline.
    pub area: AreaProperties,
    /// Radius of the lining circles \[m\] (at most the requested one).
    pub circle_radius: f64,
    /// Largest distance from the outline to the circles (see [`coverage`]) \[m\].
    pub gap: f64,
    /// Largest distance by which a circle reaches outside the outline \[m\].
    pub overhang: f64,
}

/// A body from the polygon `outline` (world coordinates at t = 0, either orientation): its
/// circles line the outline ([`line_outline`]), its mass is `density * area * thickness`, its
/// moment of inertia `density * thickness * polar_moment` about the centroid. Errors name
/// `key` (self-intersection: the two edges).
pub fn polygon_body(
    key: &str,
    name: &str,
    outline: &[[f64; 2]],
    max_radius: f64,
    tol: f64,
    density: f64,
    thickness: f64,
) -> Result<PolygonBody, ParamError> {
    let circles = line_outline(key, outline, max_radius, tol)?;
    let props = area_properties(outline);
    let (gap, overhang) = coverage(&circles, outline, tol);
    let c = props.centroid;
    let local = circles
        .iter()
        .map(|k| BodyCircle {
            local: [k.local[0] - c[0], k.local[1] - c[1]],
            radius: k.radius,
        })
        .collect::<Vec<_>>();
    let mass = density * props.area * thickness;
    let inertia = density * thickness * props.polar_moment;
    Ok(PolygonBody {
        circle_radius: circles[0].radius,
        body: Body::new(name, c, mass, inertia, local),
        area: props,
        gap,
        overhang,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_properties() {
        let r = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        let p = area_properties(&r);
        assert!((p.area - 2.0).abs() < 1e-12);
        assert!((p.centroid[0] - 1.0).abs() < 1e-12 && (p.centroid[1] - 0.5).abs() < 1e-12);
        // b h (b^2 + h^2) / 12
        assert!((p.polar_moment - 2.0 * 5.0 / 12.0).abs() < 1e-12);
        let mut rev = r.to_vec();
        rev.reverse();
        assert_eq!(area_properties(&rev).area, p.area);
    }

    #[test]
    fn nearest_rim_is_the_minimum_over_every_circle() {
        // A long bar's lining, circles of two radii, and points on, inside, beside and far
        // from it: the bucketed search gives the scan's minimum, bit for bit.
        let bar = [[0.0, 0.0], [3.0, 0.0], [3.0, 0.02], [0.0, 0.02]];
        let mut circles = line_outline("bar", &bar, 0.002, 5e-4).unwrap();
        circles.push(BodyCircle {
            local: [1.5, 0.5],
            radius: 0.05,
        });
        let index = RimIndex::new(&circles);
        let scan = |p: [f64; 2]| {
            circles
                .iter()
                .map(|c| norm(sub(p, c.local)) - c.radius)
                .fold(f64::INFINITY, f64::min)
        };
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let p = [next() * 4.0 - 0.5, next() * 2.0 - 1.0];
            assert_eq!(index.nearest(p).to_bits(), scan(p).to_bits(), "{p:?}");
        }
        for p in [[0.0, 0.0], [3.0, 0.02], [1e6, -1e6], [-1e300, 1e300]] {
            assert_eq!(index.nearest(p).to_bits(), scan(p).to_bits(), "{p:?}");
        }
        assert_eq!(RimIndex::new(&[]).nearest([0.0, 0.0]), f64::INFINITY);
    }

    #[test]
    fn bow_tie_names_its_edges() {
        let bow = [[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        let e = check_simple("bodies[0].polygon", &bow).unwrap_err();
        assert_eq!(e.key, "bodies[0].polygon");
        assert!(
            e.value.contains("edges 0") && e.value.contains("and 2"),
            "{e}"
        );
    }
}
