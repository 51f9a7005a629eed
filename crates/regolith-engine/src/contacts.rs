//! A read API of the current contacts, one record per contact carrying force (sampling stage).
//! It copies the forces the kernel stored in the last force evaluation (the same arrays
//! [`World::contact_count`], [`World::max_contact_force`] and the frame writers read), so it
//! costs nothing in the step loop and never disagrees with what the grains were pushed by.

use crate::grains::ElementClass;
use crate::world::World;

/// One side of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ContactElement {
    /// A free grain, by original id ([`crate::grains::Grains::id`]; stable across reorders).
    Grain(u32),
    /// An analytic wall, by index in [`World::walls`].
    Wall(usize),
    /// A circle of a rigid body (or of a wall made of circles), by index in [`World::bodies`].
    Body(usize),
}

/// What touches what: the friction class of the kernel, plus body-on-wall-circle contacts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactKind {
    /// Two free grains.
    GrainGrain,
    /// A grain and an analytic wall or a wall made of circles (wall friction mu_b).
    GrainWall,
    /// A grain and a body circle (body friction mu_w).
    GrainBody,
    /// A moving body's circle and a wall circle.
    BodyWall,
}

impl ContactKind {
    /// Keyword used in output tables.
    pub fn name(self) -> &'static str {
        match self {
            ContactKind::GrainGrain => "grain_grain",
            ContactKind::GrainWall => "grain_wall",
            ContactKind::GrainBody => "grain_body",
            ContactKind::BodyWall => "body_wall",
        }
    }
}

/// One contact of the last force evaluation. Forces act on `i`; `j` takes the opposite.
/// Geometry (point, normal, overlap) is that of the current state: with the integrators that
/// move grains after the force stage (all but velocity Verlet) it is one step newer than the
/// forces, so `normal_force` and `tangential_force` are the exact `force` split along a
/// normal turned by O(v dt / r).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactRecord {
    /// What touches what.
    pub kind: ContactKind,
    /// The grain (the moving body for [`ContactKind::BodyWall`]); of two grains, the smaller id.
    pub i: ContactElement,
    /// The other side.
    pub j: ContactElement,
    /// Contact point \[m\]: on the line of centres where the kernel's lever arms meet (for
    /// walls, the wall's closest point).
    pub point: [f64; 2],
    /// Unit normal from j to i.
    pub normal: [f64; 2],
    /// Force on i exactly as the kernel applied it \[N\].
    pub force: [f64; 2],
    /// `force . normal` \[N\] (positive: compression).
    pub normal_force: f64,
    /// `force . t_hat`, `t_hat = (-n_y, n_x)` \[N\] (the same for either orientation).
    pub tangential_force: f64,
    /// `r_i + r_j - distance` \[m\] (for walls `r_i - distance`).
    pub overlap: f64,
}

impl World {
    /// The contacts carrying force, sorted by `(i, j)` (the kernel's order among equals).
    /// As many as [`World::contact_count`]. Computed on demand from the stored forces.
    pub fn contacts(&self) -> Vec<ContactRecord> {
        let g = &self.grains;
        let mut body_of = vec![usize::MAX; g.len()];
        for (b, body) in self.bodies.iter().enumerate() {
            for e in body.elements() {
                body_of[e] = b;
            }
        }
        let element = |e: usize| {
            if g.class[e] == ElementClass::Grain {
                ContactElement::Grain(g.id[e])
            } else {
                ContactElement::Body(body_of[e])
            }
        };
        let mut out = Vec::with_capacity(self.contact_count());
        let p = &self.neighbors.pairs;
        for k in 0..p.i.len() {
            let force = [p.fx(k), p.fy(k)];
            if force == [0.0, 0.0] {
                continue;
            }
            let (a, b) = (p.i[k] as usize, p.j[k] as usize);
            let (dx, dy) = (g.x[a] - g.x[b], g.y[a] - g.y[b]);
            let dist = (dx * dx + dy * dy).sqrt();
            let inv = 1.0 / dist.max(1e-300);
            let normal = [dx * inv, dy * inv];
            let rsum = g.radius[a] + g.radius[b];
            // The kernel's lever of i: r_i |x_i - x_j| / (r_i + r_j) back along the normal.
            let lever = g.radius[a] * dist / rsum;
            let point = [g.x[a] - normal[0] * lever, g.y[a] - normal[1] * lever];
            let (ca, cb) = (g.class[a], g.class[b]);
            let kind = match (ca, cb) {
                (ElementClass::Grain, ElementClass::Grain) => ContactKind::GrainGrain,
                (ElementClass::Grain, ElementClass::Wall)
                | (ElementClass::Wall, ElementClass::Grain) => ContactKind::GrainWall,
                (ElementClass::Grain, _) | (_, ElementClass::Grain) => ContactKind::GrainBody,
                _ => ContactKind::BodyWall,
            };
            let (ea, eb) = (element(a), element(b));
            // Grains before bodies (their ids), the moving body before the wall circle.
            let swap = match kind {
                ContactKind::BodyWall => ca == ElementClass::Wall,
                _ => eb < ea,
            };
            let mut r = record(kind, ea, eb, point, normal, force, rsum - dist);
            if swap {
                std::mem::swap(&mut r.i, &mut r.j);
                r.normal = [-r.normal[0], -r.normal[1]];
                r.force = [-r.force[0], -r.force[1]];
            }
            out.push(r);
        }
        let wc = &self.neighbors.walls;
        for k in 0..wc.grain.len() {
            if wc.normal[k] <= 0.0 {
                continue;
            }
            let e = wc.grain[k] as usize;
            let w = wc.wall[k] as usize;
            let pos = [g.x[e], g.y[e]];
            let cp = self.walls[w].closest_point(pos);
            let (dx, dy) = (pos[0] - cp[0], pos[1] - cp[1]);
            let dist = (dx * dx + dy * dy).sqrt();
            let inv = 1.0 / dist.max(1e-300);
            out.push(record(
                ContactKind::GrainWall,
                element(e),
                ContactElement::Wall(w),
                cp,
                [dx * inv, dy * inv],
                [wc.fx[k], wc.fy[k]],
                g.radius[e] - dist,
            ));
        }
        out.sort_by_key(|r| (r.i, r.j));
        out
    }
}

/// A record with the force split along `normal` and its tangent.
fn record(
    kind: ContactKind,
    i: ContactElement,
    j: ContactElement,
    point: [f64; 2],
    normal: [f64; 2],
    force: [f64; 2],
    overlap: f64,
) -> ContactRecord {
    let [nx, ny] = normal;
    ContactRecord {
        kind,
        i,
        j,
        point,
        normal,
        force,
        normal_force: force[0] * nx + force[1] * ny,
        tangential_force: -force[0] * ny + force[1] * nx,
        overlap,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Body, BodyCircle, Damping, Friction, Grain, Integrator, Linear, Material};
    use crate::{Model, Rolling, Wall, WorldConfig};

    const R: f64 = 0.002;
    const M: f64 = 4.02e-3;
    const G: f64 = 9.81;
    const KN: f64 = 1e4;

    fn world(integrator: Integrator) -> World {
        World::new(WorldConfig {
            dt: 1e-5,
            gravity: [0.0, -G],
            material: Material {
                pairs: None,
                model: Model::Linear(Linear {
                    kn: KN,
                    kt: 500.0,
                    damping: Damping::absolute(8.97, 2.01),
                }),
                friction: Friction {
                    grain: 0.5,
                    wall: 0.5,
                    body: 0.5,
                },
                rolling: Rolling::NONE,
            },
            integrator,
            skin: None,
        })
    }

    fn grain(x: f64, y: f64) -> Grain {
        Grain {
            pos: [x, y],
            vel: [0.0; 2],
            omega: 0.0,
            radius: R,
            mass: M,
        }
    }

    fn circle_body(name: &str, pos: [f64; 2]) -> Body {
        let c = vec![BodyCircle {
            local: [0.0, 0.0],
            radius: R,
        }];
        Body::new(name, pos, 1.0, 1.0, c).fixed()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn a_grain_resting_on_a_floor_has_one_wall_contact_of_its_weight() {
        for integrator in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
            let mut w = world(integrator.clone());
            w.add_grain(grain(0.01, R));
            w.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
            w.run(30_000).unwrap();
            let c = w.contacts();
            assert_eq!(c.len(), 1, "{integrator:?}: {c:?}");
            let c = &c[0];
            assert_eq!(c.kind, ContactKind::GrainWall);
            assert_eq!(
                (c.i, c.j),
                (ContactElement::Grain(0), ContactElement::Wall(0))
            );
            assert!(close(c.normal_force, M * G, 1e-9 * M * G), "{c:?}");
            assert!(c.tangential_force.abs() < 1e-12, "{c:?}");
            assert!(close(c.normal[1], 1.0, 1e-12) && c.normal[0].abs() < 1e-12);
            assert!(close(c.overlap, M * G / KN, 1e-9 * M * G / KN), "{c:?}");
            assert!(close(c.point[0], 0.01, 1e-12) && c.point[1] == 0.0, "{c:?}");
            let kernel = w.neighbors.walls.normal.iter().cloned().fold(0.0, f64::max);
            assert_eq!(c.force, [w.grains.fx[0], w.grains.fy[0]]);
            if matches!(integrator, Integrator::VelocityVerlet) {
                // Geometry of the force evaluation: the split is the kernel's to rounding.
                assert!(close(c.normal_force, kernel, 4.0 * f64::EPSILON * kernel));
            }
        }
    }

    #[test]
    fn a_stack_on_a_body_carries_the_weight_above_each_contact() {
        let mut w = world(Integrator::SymplecticEuler);
        // Ids 0 (top) and 1 (bottom): the bottom one rests on a fixed body circle.
        w.add_grain(grain(0.0, 5.0 * R));
        w.add_grain(grain(0.0, 3.0 * R));
        w.add_body(circle_body("post", [0.0, R]));
        w.run(40_000).unwrap();
        let c = w.contacts();
        assert_eq!(c.len(), 2, "{c:?}");
        assert_eq!(c.len(), w.contact_count());
        let gg = &c[0];
        assert_eq!(gg.kind, ContactKind::GrainGrain);
        assert_eq!(
            (gg.i, gg.j),
            (ContactElement::Grain(0), ContactElement::Grain(1))
        );
        // n from j (below) to i (above).
        assert!(close(gg.normal[1], 1.0, 1e-9), "{gg:?}");
        assert!(close(gg.normal_force, M * G, 1e-6 * M * G), "{gg:?}");
        assert!(close(gg.point[1], 4.0 * R, 0.01 * R), "{gg:?}");
        let gb = &c[1];
        assert_eq!(gb.kind, ContactKind::GrainBody);
        assert_eq!(
            (gb.i, gb.j),
            (ContactElement::Grain(1), ContactElement::Body(0))
        );
        assert!(close(gb.normal_force, 2.0 * M * G, 1e-6 * M * G), "{gb:?}");
        assert_eq!(w.bodies[0].name, "post");
    }

    #[test]
    fn a_body_resting_on_wall_circles_is_i_of_a_body_wall_contact() {
        let mut w = world(Integrator::SymplecticEuler);
        let mut floor = circle_body("floor", [0.0, 0.0]);
        floor.class = ElementClass::Wall;
        w.add_body(floor);
        let c = vec![BodyCircle {
            local: [0.0, 0.0],
            radius: R,
        }];
        w.add_body(Body::new("puck", [0.0, 2.0 * R], M, 0.5 * M * R * R, c));
        w.run(40_000).unwrap();
        let c = w.contacts();
        assert_eq!(c.len(), 1, "{c:?}");
        let r = &c[0];
        assert_eq!(r.kind, ContactKind::BodyWall);
        assert_eq!(
            (r.i, r.j),
            (ContactElement::Body(1), ContactElement::Body(0))
        );
        assert!(close(r.normal[1], 1.0, 1e-9), "{r:?}");
        assert!(close(r.normal_force, M * G, 1e-6 * M * G), "{r:?}");
        assert!(
            close(r.force[1], w.bodies[1].contact_force[1], 1e-15),
            "{r:?}"
        );
    }

    /// A bed of grains poured into a box with a fixed body circle on its floor, settled.
    fn settled_bed() -> World {
        let mut w = world(Integrator::SymplecticEuler);
        let mut k = 0;
        for row in 0..6 {
            for col in 0..8 {
                // Slightly uneven sizes so the bed is not a perfect lattice.
                let r = R * (1.0 + 0.1 * (((k * 7) % 5) as f64 / 4.0 - 0.5));
                let x = 0.003 + col as f64 * 2.3 * R + if row % 2 == 1 { R } else { 0.0 };
                w.add_grain(Grain {
                    radius: r,
                    mass: M * (r / R).powi(2),
                    ..grain(x, 0.004 + row as f64 * 2.3 * R)
                });
                k += 1;
            }
        }
        for wall in crate::walls::open_box(0.0, 0.04, 0.0, 0.05) {
            w.add_wall(wall);
        }
        w.add_body(circle_body("bump", [0.02, 0.0]));
        w.run(60_000).unwrap();
        w
    }

    #[test]
    fn the_table_sums_to_the_kernels_grain_forces_and_balances_weight() {
        let w = settled_bed();
        let c = w.contacts();
        assert_eq!(c.len(), w.contact_count());
        let g = &w.grains;
        let idx = g.index_by_id();
        let n = g.n_free;
        let (mut sum, mut split) = (vec![[0.0f64; 2]; n], vec![[0.0f64; 2]; n]);
        let mut kinds = std::collections::HashSet::new();
        for r in &c {
            kinds.insert(r.kind);
            let [nx, ny] = r.normal;
            let v = [
                r.normal_force * nx - r.tangential_force * ny,
                r.normal_force * ny + r.tangential_force * nx,
            ];
            for (side, sign) in [(r.i, 1.0), (r.j, -1.0)] {
                if let ContactElement::Grain(id) = side {
                    let s = &mut sum[id as usize];
                    s[0] += sign * r.force[0];
                    s[1] += sign * r.force[1];
                    let s = &mut split[id as usize];
                    s[0] += sign * v[0];
                    s[1] += sign * v[1];
                }
            }
        }
        assert_eq!(
            kinds.len(),
            3,
            "grain-grain, grain-wall and grain-body: {kinds:?}"
        );
        let scale = w.max_contact_force();
        let mut total = [0.0; 2];
        for id in 0..n {
            let e = idx[id];
            let kernel = [g.fx[e], g.fy[e]];
            for a in 0..2 {
                // Same terms as the kernel, summed in another order.
                assert!(close(sum[id][a], kernel[a], 1e-13 * scale), "grain {id}");
                assert!(close(split[id][a], kernel[a], 1e-13 * scale), "grain {id}");
            }
            // At rest: contact forces plus weight ~ 0.
            let weight = g.mass[e] * G;
            assert!(
                close(sum[id][0], 0.0, 1e-3 * weight),
                "grain {id}: {:?}",
                sum[id]
            );
            assert!(
                close(sum[id][1], weight, 1e-3 * weight),
                "grain {id}: {:?}",
                sum[id]
            );
            total[1] += weight;
        }
        // Newton's third law: the walls and the body carry the whole weight of the bed.
        let mut support = [0.0; 2];
        for r in c.iter().filter(|r| r.kind != ContactKind::GrainGrain) {
            support[0] += r.force[0];
            support[1] += r.force[1];
        }
        assert!(
            close(support[1], total[1], 1e-3 * total[1]),
            "{support:?} {total:?}"
        );
        assert!(support[0].abs() < 1e-3 * total[1], "{support:?}");
        // Ordering: by (i, j), grains i by id, and no grain pair twice.
        assert!(c.windows(2).all(|p| (p[0].i, p[0].j) <= (p[1].i, p[1].j)));
        for r in c.iter().filter(|r| r.kind == ContactKind::GrainGrain) {
            assert!(r.i < r.j);
            assert!(r.overlap > 0.0 && r.normal_force > 0.0, "{r:?}");
        }
    }
}
