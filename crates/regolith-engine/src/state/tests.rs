//! A world saved after N steps and loaded into a fresh world built the same way continues
//! bit for bit: N + M steps straight equal N, save, load, M.

use super::*;
use crate::bodies::{Body, BodyCircle};
use crate::contact::{Damping, Friction, Linear, Model, Rolling};
use crate::grains::Grain;
use crate::walls::Wall;
use crate::world::{Drive, Material, WorldConfig};

/// A drive with a counter: its torque depends on how often it ran, so a lost counter shows.
struct Ramp {
    calls: u64,
}

impl Drive for Ramp {
    fn apply(&mut self, _t: f64, _dt: f64, bodies: &mut [Body]) {
        self.calls += 1;
        bodies[0].applied_torque = 1e-6 * self.calls as f64;
    }
    fn save_state(&self, w: &mut StateWriter) {
        w.u64(self.calls);
    }
    fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        self.calls = r.u64()?;
        Ok(())
    }
}

fn world(integrator: &str, energy: bool) -> World {
    let material = Material {
        pairs: None,
        model: Model::Linear(Linear {
            kn: 1e4,
            kt: 500.0,
            damping: Damping::absolute(8.97, 2.01),
        }),
        friction: Friction {
            grain: 0.75,
            wall: 0.5,
            body: 0.5,
        },
        rolling: Rolling {
            mu_r: 0.1,
            kr_coef: 500.0,
            cr: 0.0,
        },
    };
    let mut w = World::new(WorldConfig {
        dt: if integrator == "gear" { 2e-5 } else { 1e-4 },
        gravity: [0.0, -9.81],
        material,
        integrator: Integrator::from_name(integrator).unwrap(),
        skin: None,
    });
    // A loose random pile (seeded): it falls, collides, rebuilds and reorders.
    let mut s: u64 = 7;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    for row in 0..12 {
        for col in 0..25 {
            let r = 0.0015 + 0.001 * rnd();
            w.add_grain(Grain {
                pos: [0.006 + 0.0056 * col as f64, 0.004 + 0.0056 * row as f64],
                vel: [0.05 * (rnd() - 0.5), 0.0],
                omega: 0.0,
                radius: r,
                mass: 3200.0 * std::f64::consts::PI * r * r * 0.1,
            });
        }
    }
    for wall in crate::walls::open_box(0.0, 0.15, 0.0, 0.2) {
        w.add_wall(wall);
    }
    let mut gate = Wall::new([0.075, 0.0], [0.075, 0.03]);
    gate.remove_at = Some(0.02);
    w.add_wall(gate);
    let circles = (0..4)
        .map(|k| BodyCircle {
            local: [0.004 * (k as f64 - 1.5), 0.0],
            radius: 0.003,
        })
        .collect();
    w.add_body(Body::new("bar", [0.07, 0.08], 0.05, 1e-5, circles));
    w.add_drive(Box::new(Ramp { calls: 0 }));
    w.track_energy(energy);
    w
}

fn state_of(w: &World) -> Vec<u8> {
    let mut s = StateWriter::new();
    w.save_state(&mut s);
    s.into_bytes()
}

fn continues_bit_for_bit(integrator: &str, energy: bool) {
    let (n, m) = (700, 500);
    let mut straight = world(integrator, energy);
    straight.run(n + m).unwrap();
    let mut first = world(integrator, energy);
    first.run(n).unwrap();
    let saved = seal(&state_of(&first));
    drop(first);
    let mut resumed = world(integrator, energy);
    let mut r = StateReader::new(open(&saved).unwrap());
    resumed.load_state(&mut r).unwrap();
    r.finish().unwrap();
    resumed.run(m).unwrap();
    assert!(
        straight.neighbors.rebuilds > 2,
        "the test must cross rebuilds"
    );
    assert_eq!(straight.steps, resumed.steps);
    for (a, b) in [
        (&straight.grains.x, &resumed.grains.x),
        (&straight.grains.vy, &resumed.grains.vy),
        (&straight.grains.omega, &resumed.grains.omega),
    ] {
        let a: Vec<u64> = a.iter().map(|v| v.to_bits()).collect();
        let b: Vec<u64> = b.iter().map(|v| v.to_bits()).collect();
        assert_eq!(a, b, "{integrator}");
    }
    assert_eq!(
        state_of(&straight),
        state_of(&resumed),
        "{integrator}: whole state"
    );
    if energy {
        let (a, b) = (straight.energy(), resumed.energy());
        assert_eq!(a.dissipated().to_bits(), b.dissipated().to_bits());
        assert_eq!(a.input().to_bits(), b.input().to_bits());
    }
}

#[test]
fn state_round_trip_symplectic_euler() {
    continues_bit_for_bit("symplectic_euler", false);
}

#[test]
fn state_round_trip_velocity_verlet_with_energy() {
    continues_bit_for_bit("velocity_verlet", true);
}

#[test]
fn state_round_trip_gear() {
    continues_bit_for_bit("gear", false);
}

#[test]
fn state_of_an_unstepped_world_loads() {
    let a = world("symplectic_euler", false);
    let mut b = world("symplectic_euler", false);
    b.load_state(&mut StateReader::new(&state_of(&a))).unwrap();
    let (mut a, mut b) = (a, b);
    a.run(50).unwrap();
    b.run(50).unwrap();
    assert_eq!(state_of(&a), state_of(&b));
}

#[test]
fn state_of_another_world_is_refused_naming_the_difference() {
    let mut a = world("symplectic_euler", false);
    a.run(10).unwrap();
    let bytes = state_of(&a);
    let mut other = world("velocity_verlet", false);
    let e = other.load_state(&mut StateReader::new(&bytes)).unwrap_err();
    assert!(e.0.contains("integrator"), "{e}");
    let mut more = world("symplectic_euler", false);
    more.add_wall(Wall::new([0.0, 0.1], [0.1, 0.1]));
    let e = more.load_state(&mut StateReader::new(&bytes)).unwrap_err();
    assert!(e.0.contains("walls"), "{e}");
}

#[test]
fn state_envelope_finds_truncation_corruption_and_version() {
    let mut a = world("symplectic_euler", false);
    a.run(5).unwrap();
    let file = seal(&state_of(&a));
    assert!(open(&file).is_ok());
    for cut in [0, 5, 19, 100, file.len() - 1] {
        let e = open(&file[..cut]).unwrap_err();
        assert!(e.0.contains("truncated"), "{cut}: {e}");
    }
    for at in [40, file.len() / 2, file.len() - 3] {
        let mut bad = file.clone();
        bad[at] ^= 0x10;
        let e = open(&bad).unwrap_err();
        assert!(e.0.contains("corrupt"), "{at}: {e}");
    }
    let mut v2 = file.clone();
    v2[8] = 99;
    assert!(open(&v2).unwrap_err().0.contains("version 99"));
    assert!(open(b"hello world, this is text")
        .unwrap_err()
        .0
        .contains("not a regolith state"));
}

#[test]
fn state_reader_refuses_lengths_past_the_end() {
    let mut w = StateWriter::new();
    w.u64(u64::MAX / 2);
    let b = w.into_bytes();
    assert!(StateReader::new(&b).f64s().is_err());
}

#[test]
fn state_gives_its_grains_to_a_fresh_world() {
    let mut a = world("symplectic_euler", false);
    a.run(300).unwrap();
    let bytes = state_of(&a);
    let mut b = world("symplectic_euler", false);
    b.take_free_grains(&mut StateReader::new(&bytes)).unwrap();
    let n = a.grains.n_free;
    assert_eq!(a.grains.x[..n], b.grains.x[..n]);
    assert_eq!(a.grains.id[..n], b.grains.id[..n]);
    assert_eq!(b.bodies[0].pos, [0.07, 0.08], "the body stays this world's");
    b.run(10).unwrap();
    let e = b
        .take_free_grains(&mut StateReader::new(&bytes))
        .unwrap_err();
    assert!(e.0.contains("before the first step"), "{e}");
}

#[test]
fn format_2_states_without_a_joint_section_still_load() {
    let mut a = world("symplectic_euler", false);
    a.run(50).unwrap();
    let v3 = state_of(&a);
    // Format 2 ends with the drives' state and "end of world"; format 3 puts the `joints`
    // section (tag and a count, here 0) in between.
    let mut tail = StateWriter::new();
    tail.tag("joints");
    tail.usize(0);
    tail.tag("end of world");
    let tail = tail.into_bytes();
    assert!(v3.ends_with(&tail));
    let mut end = StateWriter::new();
    end.tag("end of world");
    let v2 = [&v3[..v3.len() - tail.len()], &end.into_bytes()[..]].concat();
    let mut file = seal(&v2);
    file[8..12].copy_from_slice(&2u32.to_le_bytes());
    let mut b = world("symplectic_euler", false);
    b.load_state(&mut StateReader::new(open(&file).unwrap()))
        .unwrap();
    a.run(50).unwrap();
    b.run(50).unwrap();
    assert_eq!(a.grains.x, b.grains.x);
    assert_eq!(a.bodies[0].angle, b.bodies[0].angle);
    let mut v1 = file.clone();
    v1[8..12].copy_from_slice(&1u32.to_le_bytes());
    assert!(open(&v1).unwrap_err().0.contains("version 1"));
}

#[test]
fn format_3_states_without_motor_work_still_load() {
    let mut a = world("symplectic_euler", true);
    a.run(50).unwrap();
    let v4 = state_of(&a);
    // Format 3's energy books end at the mismatch count; format 4 adds the motor work (0
    // here: the world has no joints) under its own tag.
    let mut extra = StateWriter::new();
    extra.tag("motor work");
    extra.f64(0.0);
    let extra = extra.into_bytes();
    let at = v4
        .windows(extra.len())
        .position(|w| w == &extra[..])
        .expect("format 4 writes the motor work");
    let v3 = [&v4[..at], &v4[at + extra.len()..]].concat();
    let mut file = seal(&v3);
    file[8..12].copy_from_slice(&3u32.to_le_bytes());
    let mut b = world("symplectic_euler", true);
    b.load_state(&mut StateReader::new(open(&file).unwrap()))
        .unwrap();
    a.run(50).unwrap();
    b.run(50).unwrap();
    assert_eq!(a.grains.x, b.grains.x);
    assert_eq!(a.energy(), b.energy());
}
