//! The appendage scenarios (seed 4.3, 2.4.1, Appendix A) and custom polygon bodies: documented
//! grain counts, an exact prescribed rotation, columns that come to rest, polygon coverage.

use regolith_engine::bodies::BodyCircle;
use regolith_io::scenario::{Appendage, Kind, Scenario};
use regolith_testbeds::column::{column_world, run_column, ColumnParams};
use regolith_testbeds::pendulum::{pendulum_world, run_pendulum, PendulumParams};
use regolith_testbeds::polygon::{self, coverage, polygon_body};
use regolith_testbeds::projectile::{projectile_world, ProjectileParams};

#[test]
fn built_in_scenarios_build_with_their_documented_grain_counts() {
    // pendulum.rs: 26 rows alternating 81 and 80 disks of 3.5 mm; the experiment's 40 x 13.
    let p = pendulum_world(&PendulumParams::default()).unwrap();
    assert_eq!(p.world.grain_count(), 2093);
    assert_eq!(PendulumParams::default().grain_count(), 2093);
    let e = pendulum_world(&PendulumParams::experiment()).unwrap();
    assert_eq!(e.world.grain_count(), 520);
    // projectile.rs: 329 nylon grains (Tanaka et al.), square or hexagonal.
    let q = projectile_world(&ProjectileParams::default()).unwrap();
    assert_eq!(q.world.grain_count(), 329);
    let h = projectile_world(&ProjectileParams::hexagonal()).unwrap();
    assert_eq!(h.world.grain_count(), 329);
    // column.rs: the fill places generated_count() grains before settling and trimming.
    let c = ColumnParams::default();
    let w = column_world(&c).unwrap();
    assert_eq!(w.world.grain_count(), c.generated_count());
    // The built-in texts give the same parameters as the engine's defaults.
    for name in ["pendulum", "projectile", "column"] {
        let kind = Kind::from_name(name).unwrap();
        let s = Scenario::builtin(name, &[]).unwrap();
        assert_eq!(s.appendage, Appendage::default_of(kind), "{name}");
        assert!(s.appendage.is_some(), "{name}");
    }
}

#[test]
fn pendulum_rotation_is_prescribed_exactly() {
    let p = PendulumParams {
        omega: 20.0,
        duration: Some(0.02),
        settle_time: 0.002,
        ..Default::default()
    };
    let setup = pendulum_world(&p).unwrap();
    let run = run_pendulum(setup, |_| {}).unwrap();
    assert!(run.rows.len() > 10);
    for r in &run.rows {
        let expected = p.start_angle + p.omega * r.t;
        assert!(
            (r.angle - expected).abs() < 1e-12,
            "t = {}: angle {} expected {expected}",
            r.t,
            r.angle
        );
        if r.t > 0.0 {
            assert_eq!(r.omega, p.omega, "t = {}", r.t);
        }
    }
}

fn column_comes_to_rest(aspect: f64) {
    let p = ColumnParams {
        aspect,
        ..Default::default()
    };
    let run = run_column(column_world(&p).unwrap(), |_| {}).unwrap();
    let s = run.summary;
    assert!(s.at_rest, "a = {aspect}: not at rest: {s:?}");
    assert!(s.stop_time.is_finite() && s.stop_time > 0.0, "{s:?}");
    assert!(s.runout_normalized > 0.0, "{s:?}");
    // The profile ends flatter than it started.
    assert!(s.final_height < s.initial_height, "{s:?}");
}

#[test]
fn a_low_column_comes_to_rest() {
    column_comes_to_rest(0.5);
}

#[test]
fn a_tall_column_comes_to_rest() {
    column_comes_to_rest(4.0);
}

#[test]
fn a_polygon_body_is_covered_by_its_circles() {
    // An L-shaped foot: a concave corner and five convex ones, one sharp-ish.
    let outline = [
        [0.0, 0.0],
        [0.06, 0.0],
        [0.06, 0.012],
        [0.015, 0.012],
        [0.015, 0.05],
        [0.0, 0.05],
    ];
    let tol = polygon::DEFAULT_TOLERANCE;
    let pb = polygon_body(
        "bodies[0].polygon",
        "foot",
        &outline,
        0.003,
        tol,
        2700.0,
        0.01,
    )
    .unwrap();
    // Circles back in the outline's frame.
    let c = pb.body.pos;
    let circles: Vec<BodyCircle> = pb
        .body
        .circles
        .iter()
        .map(|k| BodyCircle {
            local: [k.local[0] + c[0], k.local[1] + c[1]],
            radius: k.radius,
        })
        .collect();
    let (gap, overhang) = coverage(&circles, &outline, tol);
    assert!(gap <= tol, "gap {gap}");
    assert!(overhang <= tol, "overhang {overhang}");
    // Mass and centroid of the area, not of the circles.
    let area = 0.06 * 0.012 + 0.015 * 0.038;
    assert!((pb.body.mass - 2700.0 * 0.01 * area).abs() < 1e-12);
    let cx = (0.06 * 0.012 * 0.03 + 0.015 * 0.038 * 0.0075) / area;
    assert!((c[0] - cx).abs() < 1e-12, "centroid x {} vs {cx}", c[0]);
}
