//! Builds a robot world: the bed (the wheel's builder of lattices and poured beds, Table 3.2
//! grains in an open box), each link as a body lined with circles ([`crate::outline`],
//! [`crate::polygon`]), the robot placed `robot.clearance` above the bed's top, and its
//! joints and motors (regolith-engine `joints`).

use super::description::{LinkSpec, WORLD};
use super::RobotParams;
use crate::outline::Shape;
use crate::params::ParamError;
use crate::polygon;
use crate::shapes;
use regolith_engine::bodies::{Body, BodyCircle, BodyId};
use regolith_engine::world::{World, WorldConfig};
use regolith_engine::{walls, Joint, JointId, JointKind, Motor};

/// A link's body before placement: circles about its centre of mass, in the robot frame.
#[derive(Clone, Debug)]
pub struct LinkBody {
    /// Centre of mass in the robot frame [m].
    pub com: [f64; 2],
    /// Mass [kg] and inertia about the centre of mass [kg m^2].
    pub mass: f64,
    /// Inertia [kg m^2].
    pub inertia: f64,
    /// Circles about the centre of mass (world orientation at the start).
    pub circles: Vec<BodyCircle>,
}

fn rotate(p: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The body of link `k` in the robot frame: outline placed at its pose and lined with
/// circles; mass from density x area x thickness unless given (inertia then scaled to it).
pub fn link_body(p: &RobotParams, k: usize, l: &LinkSpec) -> Result<LinkBody, ParamError> {
    let key = format!("links[{k}].shape");
    let rc = p.circle_radius_of(l);
    let tol = polygon::DEFAULT_TOLERANCE.min(0.25 * rc);
    let density = l.density.unwrap_or(p.density);
    let place = |q: [f64; 2]| {
        let r = rotate(q, l.angle);
        [r[0] + l.position[0], r[1] + l.position[1]]
    };
    let (com, area_mass, area_inertia, circles) = match (&l.shape, l.shape.outline(&key, tol)?) {
        (_, Some(outline)) => {
            let world: Vec<[f64; 2]> = outline.iter().map(|&q| place(q)).collect();
            fits_the_bed(p, &key, &world)?;
            let b = polygon::polygon_body(&key, &l.name, &world, rc, tol, density, p.thickness)?;
            match l.shape.exact_area() {
                // The formula rather than the chords of its outline (a C-leg's arcs).
                Some(a) => {
                    let com = place(a.centroid);
                    let d = [b.body.pos[0] - com[0], b.body.pos[1] - com[1]];
                    let circles = b
                        .body
                        .circles
                        .iter()
                        .map(|c| BodyCircle {
                            local: [c.local[0] + d[0], c.local[1] + d[1]],
                            radius: c.radius,
                        })
                        .collect();
                    let m = density * a.area * p.thickness;
                    (com, m, density * p.thickness * a.polar_moment, circles)
                }
                None => (b.body.pos, b.body.mass, b.body.inertia, b.body.circles),
            }
        }
        (
            Shape::Wheel {
                radius,
                lugs,
                lug_length,
                lug_width,
            },
            None,
        ) => {
            crate::params::positive(&format!("{key}.radius"), *radius)?;
            let r = radius + lug_length.max(0.0);
            fits_the_bed(p, &key, &[[-r, 0.0], [r, 0.0]])?;
            let circles = shapes::lugged_wheel(*radius, *lugs, *lug_length, *lug_width, rc)
                .into_iter()
                .map(|c| BodyCircle {
                    local: rotate(c.local, l.angle),
                    radius: c.radius,
                })
                .collect();
            let a = l.shape.exact_area().expect("a wheel's area");
            let m = density * a.area * p.thickness;
            (
                l.position,
                m,
                density * p.thickness * a.polar_moment,
                circles,
            )
        }
        _ => unreachable!("every shape but the wheel has an outline"),
    };
    let mass = l.mass.unwrap_or(area_mass);
    let inertia = l.inertia.unwrap_or(area_inertia * mass / area_mass);
    Ok(LinkBody {
        com,
        mass,
        inertia,
        circles,
    })
}

/// A link must fit in the bed's length (the robot starts inside it): checked on the outline
/// before it is lined with circles, which for a link of many metres would take long.
fn fits_the_bed(p: &RobotParams, key: &str, outline: &[[f64; 2]]) -> Result<(), ParamError> {
    let (lo, hi) = outline
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q[0]), hi.max(q[0]))
        });
    let length = hi - lo;
    if length <= p.bed.length {
        return Ok(());
    }
    Err(ParamError::new(
        key,
        format!("a link {length:.4} m long"),
        format!(
            "a link no longer than the bed (bed.length = {} m), which the robot starts in",
            p.bed.length
        ),
    ))
}

/// Lowest and highest circle extent of the links, and their x range, in the robot frame.
fn extent(bodies: &[LinkBody]) -> ([f64; 2], [f64; 2]) {
    let (mut x, mut y) = (
        [f64::INFINITY, f64::NEG_INFINITY],
        [f64::INFINITY, f64::NEG_INFINITY],
    );
    for b in bodies {
        for c in &b.circles {
            let p = [b.com[0] + c.local[0], b.com[1] + c.local[1]];
            x = [x[0].min(p[0] - c.radius), x[1].max(p[0] + c.radius)];
            y = [y[0].min(p[1] - c.radius), y[1].max(p[1] + c.radius)];
        }
    }
    (x, y)
}

/// Links that are not joined to each other must start apart: a robot's bodies do not touch
/// each other, so an overlap at the start would stay (a modelling slip).
fn check_overlaps(p: &RobotParams, bodies: &[LinkBody]) -> Result<(), ParamError> {
    for b in 1..bodies.len() {
        for a in 0..b {
            if p.robot.joined(a, b) {
                continue;
            }
            let depth = overlap(&bodies[a], &bodies[b]);
            if depth > 1e-9 {
                let l = &p.robot.links;
                return Err(ParamError::new(
                    &format!("links[{b}].position"),
                    format!("[{}, {}]", l[b].position[0], l[b].position[1]),
                    format!(
                        "link \"{}\" overlaps link \"{}\" (links[{a}]) by {depth:.3e} m at the \
                         start; allowed: positions where links that no joint connects directly \
                         start apart",
                        l[b].name, l[a].name
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Largest overlap between a circle of `a` and one of `b` [m] (0 when apart).
fn overlap(a: &LinkBody, b: &LinkBody) -> f64 {
    let mut worst = 0.0f64;
    for ca in &a.circles {
        let pa = [a.com[0] + ca.local[0], a.com[1] + ca.local[1]];
        for cb in &b.circles {
            let pb = [b.com[0] + cb.local[0], b.com[1] + cb.local[1]];
            let d = ((pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2)).sqrt();
            worst = worst.max(ca.radius + cb.radius - d);
        }
    }
    worst
}

/// A robot world ready to run.
pub struct RobotSetup {
    /// The world at t = 0.
    pub world: World,
    /// Body of each link, in link order.
    pub links: Vec<BodyId>,
    /// Engine joint of each joint, in joint order.
    pub joints: Vec<JointId>,
    /// Top of the bed as built [m].
    pub bed_top: f64,
    /// Steps of the settle and drive phases and between rows.
    pub steps: (u64, u64, u64),
    /// The parameters.
    pub params: RobotParams,
}

/// Adds the bed's grains and walls; returns the bed's top [m].
fn add_bed(p: &RobotParams, world: &mut World, height: f64) -> f64 {
    let top = p.bed.pour(world, |r| p.grain_mass(r));
    for w in walls::open_box(0.0, p.bed.length, 0.0, height) {
        world.add_wall(w);
    }
    top
}

/// The links' bodies in the robot frame, with their x and y extents [m].
pub type Geometry = (Vec<LinkBody>, [f64; 2], [f64; 2]);

/// Validates `p` and its links' geometry (overlaps, the bed's length); gives the links'
/// bodies in the robot frame and their x and y extents.
pub fn geometry(p: &RobotParams) -> Result<Geometry, ParamError> {
    p.validate()?;
    let bodies = p
        .robot
        .links
        .iter()
        .enumerate()
        .map(|(k, l)| link_body(p, k, l))
        .collect::<Result<Vec<_>, _>>()?;
    check_overlaps(p, &bodies)?;
    let (xs, ys) = extent(&bodies);
    if p.x + xs[0] < 0.0 || p.x + xs[1] > p.bed.length {
        return Err(ParamError::new(
            "robot.x",
            p.x,
            format!(
                "the robot ([{:.4}, {:.4}] m about robot.x) must start inside the bed: allowed \
                 {:.4} <= robot.x <= {:.4}",
                xs[0],
                xs[1],
                -xs[0],
                p.bed.length - xs[1]
            ),
        ));
    }
    Ok((bodies, xs, ys))
}

/// Validates `p` and builds the world (see the module notes).
pub fn robot_world(p: &RobotParams) -> Result<RobotSetup, ParamError> {
    let (bodies, _, ys) = geometry(p)?;
    let (world, bed_top) = world_with_bed(p, ys);
    crate::params::stable_dt(p.integrator.dt, &world)?;
    add_robot(p, world, &bodies, ys, bed_top)
}

/// Validates `p` and builds the robot alone, its lowest point `robot.clearance` above
/// `top` [m], in a world with no grains and no walls: the multibody for a surrogate of the
/// bed that loads the links from outside (RFT, regolith-rft), the links, joints, motors and
/// steps exactly as [`robot_world`] builds them.
pub fn robot_world_without_bed(p: &RobotParams, top: f64) -> Result<RobotSetup, ParamError> {
    let (bodies, _, ys) = geometry(p)?;
    add_robot(p, World::new(world_config(p)), &bodies, ys, top)
}

/// Validates `p` and builds its bed alone, as [`robot_world`] does (grains and walls, no
/// robot); gives the world and the bed's top as built [m].
pub fn bed_world(p: &RobotParams) -> Result<(World, f64), ParamError> {
    let (_, _, ys) = geometry(p)?;
    Ok(world_with_bed(p, ys))
}

/// A world of `p`'s bed, its box tall enough for a robot of y extent `ys`; gives the bed's
/// top as built [m].
fn world_with_bed(p: &RobotParams, ys: [f64; 2]) -> (World, f64) {
    let mut world = World::new(world_config(p));
    let height = 2.0 * p.bed.depth + (ys[1] - ys[0]) + p.clearance;
    let top = add_bed(p, &mut world, height);
    (world, top)
}

fn world_config(p: &RobotParams) -> WorldConfig {
    WorldConfig {
        dt: p.integrator.dt,
        gravity: [0.0, -9.81],
        material: p.material.contact_material_with(p.friction, &p.pairs),
        integrator: p.integrator.kind.integrator(),
        skin: None,
    }
}

/// Adds the links of `bodies` (y extent `ys` in the robot frame) placed `robot.clearance`
/// above `bed_top`, and their joints and motors, to `world`.
fn add_robot(
    p: &RobotParams,
    mut world: World,
    bodies: &[LinkBody],
    ys: [f64; 2],
    bed_top: f64,
) -> Result<RobotSetup, ParamError> {
    let links = &p.robot.links;
    let shift = [p.x, bed_top + p.clearance - ys[0]];
    let moved = |q: [f64; 2]| [q[0] + shift[0], q[1] + shift[1]];
    let ids: Vec<BodyId> = bodies
        .iter()
        .zip(links)
        .map(|(b, l)| {
            world.add_body(Body::new(
                &l.name,
                moved(b.com),
                b.mass,
                b.inertia,
                b.circles.clone(),
            ))
        })
        .collect();
    let mut joints = Vec::new();
    for j in &p.robot.joints {
        let at = moved(j.at);
        let local = |id: BodyId| {
            let c = world.bodies[id.0].pos;
            [at[0] - c[0], at[1] - c[1]]
        };
        let parent = j
            .parent
            .as_deref()
            .filter(|n| *n != WORLD)
            .map(|n| ids[p.robot.link(n).expect("validated")]);
        let child = ids[p.robot.link(&j.child).expect("validated")];
        let kind = match j.kind {
            JointKind::Prismatic { axis } => {
                let n = (axis[0] * axis[0] + axis[1] * axis[1]).sqrt();
                JointKind::Prismatic {
                    axis: [axis[0] / n, axis[1] / n],
                }
            }
            k => k,
        };
        let mut joint = Joint::new(
            &j.name,
            parent,
            child,
            kind,
            parent.map_or(at, local),
            local(child),
        );
        joint.limits = j.limits;
        joint.damping = j.damping;
        joint.motor = j.motor.map(|m| Motor {
            mode: m.mode,
            max_effort: m.max_effort,
        });
        joints.push(world.add_joint(joint)?);
    }
    let steps = (
        crate::params::steps_of(p.settle_time, p.integrator.dt),
        crate::params::steps_of(p.duration, p.integrator.dt),
        crate::params::steps_of(p.output_interval, p.integrator.dt).max(1),
    );
    Ok(RobotSetup {
        world,
        links: ids,
        joints,
        bed_top,
        steps,
        params: p.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn link_mass_and_inertia_come_from_the_area_unless_given() {
        let p = super::super::hexapod();
        let leg = &p.robot.links[1];
        let b = link_body(&p, 1, leg).unwrap();
        let exact = leg.shape.exact_area().unwrap();
        let m = p.density * exact.area * p.thickness;
        assert!((b.mass - m).abs() < 1e-3 * m, "{} vs {m}", b.mass);
        let i = p.density * p.thickness * exact.polar_moment;
        assert!((b.inertia - i).abs() < 1e-3 * i, "{} vs {i}", b.inertia);
        // The chassis gives its mass: the inertia scales with it.
        let c = link_body(&p, 0, &p.robot.links[0]).unwrap();
        assert_eq!(c.mass, 1.0);
        assert!((c.inertia - (0.2f64.powi(2) + 0.03f64.powi(2)) / 12.0).abs() < 1e-9);
    }

    #[test]
    fn unjoined_links_may_not_overlap() {
        let mut p = super::super::hexapod();
        // The rear leg (up) moved next to the front one's hip (down).
        let x = p.robot.links[1].position[0] + 0.01;
        p.robot.links[2].position = [x, 0.0];
        p.robot.joints[1].at = [x, 0.0];
        let e = robot_world(&p).err().unwrap();
        assert_eq!(e.key, "links[2].position", "{e}");
        assert!(e.allowed.contains("overlaps link \"front_leg\""), "{e}");
    }
}
