//! One calibration case in the DEM: a thin plate of circles at attack angle `beta`, held in a
//! poured bed while it settles, then pushed at constant speed along `gamma`; the grains'
//! force on it over the middle half of its path, per unit area and depth, is
//! `(alpha_x, alpha_z) = (-F_x, F_y) / (|z| A)` (the sign convention of [`crate::map`]).

use super::plan::Plan;
use regolith_engine::bodies::{Dof, Schedule};
use regolith_engine::grains::Grain;
use regolith_engine::world::{Material, World, WorldConfig};
use regolith_engine::{walls, Integrator};
use regolith_testbeds::observe::wheel::surface_height;
use regolith_testbeds::polygon;
use regolith_testbeds::shapes::{self, BedSpec};

/// The medium a calibration measures: a scenario's contact material and grains.
#[derive(Clone, Debug)]
pub struct MediumSpec {
    /// Contact material (its body friction acts on the plate).
    pub material: Material,
    /// Integrator.
    pub integrator: Integrator,
    /// Time step [s].
    pub dt: f64,
    /// Gravity [m/s^2].
    pub gravity: [f64; 2],
    /// Smallest and largest grain radius [m].
    pub radius: (f64, f64),
    /// Grain density [kg/m^3].
    pub density: f64,
    /// Out-of-plane thickness of the grains and the plate [m].
    pub thickness: f64,
}

/// What one case measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// Mean alpha_x over the window [N/m^3].
    pub alpha_x: f64,
    /// Mean alpha_z over the window [N/m^3].
    pub alpha_z: f64,
    /// The settled surface height [m].
    pub surface: f64,
    /// Depth of the plate's centre below that surface at the middle of its path [m] (the
    /// plan's `plate.depth`, within the settling around the plate).
    pub depth: f64,
    /// Grains in the bed.
    pub grains: usize,
    /// Steps taken.
    pub steps: u64,
}

fn new_world(m: &MediumSpec, plan: &Plan) -> World {
    let mut world = World::new(WorldConfig {
        dt: m.dt,
        gravity: m.gravity,
        material: m.material,
        integrator: m.integrator.clone(),
        skin: None,
    });
    for w in walls::open_box(0.0, plan.bed_length, 0.0, 2.0 * plan.bed_depth) {
        world.add_wall(w);
    }
    world
}

/// Grains as (position, radius) [m].
pub type Grains = Vec<([f64; 2], f64)>;

/// The bed of `seed` settled on its own for `run.settle_time`: its grains and its surface
/// height [m]. The plate is placed below this surface, not below the built one: a random
/// packing fills about half its box and settles well below its top.
pub fn settled_bed(m: &MediumSpec, plan: &Plan, seed: u64) -> Result<(Grains, f64), String> {
    let spec = BedSpec {
        length: plan.bed_length,
        depth: plan.bed_depth,
        radius_min: m.radius.0,
        radius_max: m.radius.1,
        packing: plan.packing,
        gap: 0.0005,
        seed,
    };
    let mut world = new_world(m, plan);
    for (pos, radius) in shapes::bed(&spec) {
        world.add_grain(grain(m, pos, radius));
    }
    let settle = ((plan.settle_time / m.dt).round() as u64).max(1);
    for _ in 0..settle {
        world.step().map_err(|e| e.to_string())?;
    }
    let g = &world.grains;
    let grains = (0..g.n_free)
        .map(|i| ([g.x[i], g.y[i]], g.radius[i]))
        .collect();
    Ok((grains, surface_height(&world, None)))
}

fn grain(m: &MediumSpec, pos: [f64; 2], radius: f64) -> Grain {
    Grain {
        pos,
        vel: [0.0; 2],
        omega: 0.0,
        radius,
        mass: m.density * std::f64::consts::PI * radius * radius * m.thickness,
    }
}

/// The plate's path must lie in the settled bed: its lowest point a few grains above the
/// floor (the plan's check uses the built depth, which a random packing does not keep).
fn check_floor(m: &MediumSpec, plan: &Plan, surface: f64) -> Result<(), String> {
    let lowest = surface - plan.depth - 0.5 * (plan.width + plan.travel);
    let clear = 4.0 * m.radius.1;
    if lowest < clear {
        return Err(format!(
            "bed.depth = {}: the bed settles to {surface:.4} m, too shallow for the plate's \
             path; allowed: plate.depth + (plate.width + plate.travel) / 2 < {:.4} m \
             (settled surface less 4 grain radii), or a deeper bed",
            plan.bed_depth,
            surface - clear
        ));
    }
    Ok(())
}

/// Runs one case: plate at `beta_deg`, pushed along `gamma_deg`, in the bed of `seed`.
pub fn run_case(
    m: &MediumSpec,
    plan: &Plan,
    beta_deg: f64,
    gamma_deg: f64,
    seed: u64,
) -> Result<Measured, String> {
    let bed = settled_bed(m, plan, seed)?;
    run_case_in(m, plan, beta_deg, gamma_deg, &bed)
}

/// [`run_case`] in a bed already settled by [`settled_bed`] (the cases of one seed share
/// it: the settle does not depend on the plate).
pub fn run_case_in(
    m: &MediumSpec,
    plan: &Plan,
    beta_deg: f64,
    gamma_deg: f64,
    bed: &(Grains, f64),
) -> Result<Measured, String> {
    let (beta, gamma) = (beta_deg.to_radians(), gamma_deg.to_radians());
    let dir = [gamma.cos(), -gamma.sin()];
    let (grains, settled) = (&bed.0, bed.1);
    check_floor(m, plan, settled)?;
    let mut world = new_world(m, plan);
    // The middle of the path: the bed's middle, plate.depth below the settled surface.
    let mid = [0.5 * plan.bed_length, settled - plan.depth];
    let start = [
        mid[0] - 0.5 * plan.travel * dir[0],
        mid[1] - 0.5 * plan.travel * dir[1],
    ];
    let (u, v) = ([beta.cos(), beta.sin()], [-beta.sin(), beta.cos()]);
    let (hw, ht) = (0.5 * plan.width, 0.5 * plan.thickness);
    let mut kept = 0usize;
    for &(pos, radius) in grains {
        // Grains where the plate starts are left out (the bed settles again around it).
        let d = [pos[0] - start[0], pos[1] - start[1]];
        let (a, b) = (d[0] * u[0] + d[1] * u[1], d[0] * v[0] + d[1] * v[1]);
        if a.abs() < hw + radius && b.abs() < ht + radius {
            continue;
        }
        kept += 1;
        world.add_grain(grain(m, pos, radius));
    }
    let at = |x: f64, y: f64| {
        [
            start[0] + x * u[0] + y * v[0],
            start[1] + x * u[1] + y * v[1],
        ]
    };
    let outline = [at(-hw, -ht), at(hw, -ht), at(hw, ht), at(-hw, ht)];
    let shape = polygon::polygon_body(
        "plate",
        "plate",
        &outline,
        ht,
        polygon::DEFAULT_TOLERANCE.min(0.25 * ht),
        1000.0,
        m.thickness,
    )
    .map_err(|e| format!("the plate cannot be lined with circles: {e}"))?;
    let settle = ((plan.settle_time / m.dt).round() as u64).max(1);
    let ts = settle as f64 * m.dt;
    let ramp = |v: f64| {
        Schedule::from_table("plate", &[(0.0, 0.0), (ts, 0.0), (ts, v)])
            .expect("a valid velocity table")
    };
    let mut body = shape.body;
    body.gravity = false;
    body.motion = [
        Dof::Prescribed(ramp(plan.speed * dir[0])),
        Dof::Prescribed(ramp(plan.speed * dir[1])),
        Dof::fixed(),
    ];
    let id = world.add_body(body);
    for _ in 0..settle {
        world.step().map_err(|e| e.to_string())?;
    }
    // The surface away from the plate's path (columns within this of the middle are left
    // out; a bed too narrow for that falls back to its highest grain top).
    let half = hw + 0.5 * plan.travel + 4.0 * m.radius.1;
    let surface = surface_height(&world, Some((mid[0], half)));
    let drive = ((plan.travel / plan.speed / m.dt).round() as u64).max(4);
    let area = plan.width * m.thickness;
    let (mut sx, mut sz, mut n) = (0.0, 0.0, 0u64);
    let mut mid_depth = f64::NAN;
    for k in 0..drive {
        world.step().map_err(|e| e.to_string())?;
        if k == drive / 2 {
            mid_depth = surface - world.bodies[id.0].pos[1];
        }
        if k >= drive / 4 && k < 3 * drive / 4 {
            let b = &world.bodies[id.0];
            let depth = surface - b.pos[1];
            if depth > 0.0 {
                sx += -b.contact_force[0] / (depth * area);
                sz += b.contact_force[1] / (depth * area);
                n += 1;
            }
        }
    }
    let n = n.max(1) as f64;
    Ok(Measured {
        alpha_x: sx / n,
        alpha_z: sz / n,
        surface,
        depth: mid_depth,
        grains: kept,
        steps: world.steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny hexagonal bed of the wheel's grains, a plate pushed a few millimetres.
    fn tiny() -> (MediumSpec, Plan) {
        let p = regolith_testbeds::wheel::WheelParams::default();
        let medium = MediumSpec {
            material: p.contact_material(),
            integrator: Integrator::SymplecticEuler,
            dt: p.dt,
            gravity: p.gravity,
            radius: p.bed.radius_range(),
            density: p.material.density,
            thickness: p.thickness,
        };
        let plan = Plan::parse(
            "[plate]\nwidth = 0.012\ndepth = 0.03\nspeed = 0.1\ntravel = 0.01\n\
             [bed]\nlength = 0.08\ndepth = 0.06\npacking = \"hexagonal\"\n\
             [run]\nsettle_time = 0.02\n",
            "test",
        )
        .unwrap();
        (medium, plan)
    }

    /// A random packing fills about half its box and settles far below its built top: the
    /// plate must still run `plate.depth` below the settled surface, not above it.
    #[test]
    fn the_plate_runs_at_its_depth_below_a_settled_random_bed() {
        let (m, mut plan) = tiny();
        plan.packing = regolith_testbeds::shapes::Packing::Random;
        plan.bed_depth = 0.12;
        plan.settle_time = 0.15;
        let r = run_case(&m, &plan, 0.0, 90.0, 1).unwrap();
        assert!(r.surface < 0.8 * plan.bed_depth, "the bed settled: {r:?}");
        let slack = 2.0 * m.radius.1;
        assert!((r.depth - plan.depth).abs() < slack, "{r:?}");
        assert!(r.alpha_z > 0.0, "a submerged plate is resisted: {r:?}");
    }

    #[test]
    fn a_plate_pushed_down_is_resisted_more_than_one_pulled_up() {
        let (m, plan) = tiny();
        let down = run_case(&m, &plan, 0.0, 90.0, 1).unwrap();
        let up = run_case(&m, &plan, 0.0, -90.0, 1).unwrap();
        assert!(down.alpha_z > 0.0, "{down:?}");
        assert!(down.alpha_z > up.alpha_z.abs(), "{down:?} {up:?}");
        assert!(down.grains > 100);
    }
}
