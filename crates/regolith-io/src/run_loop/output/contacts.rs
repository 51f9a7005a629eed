//! The `contacts` frame format: `frames/NNNNNN_contacts.csv`, one row per contact carrying
//! force in the last force evaluation ([`World::contacts`], computed at frame time only).
//!
//! Columns ([`CONTACT_COLUMNS`]): `kind` (`grain_grain`, `grain_wall`, `grain_body`,
//! `body_wall`), `i` and `j` (the two sides: a grain as its id, the `id` of the csv frame; an
//! analytic wall as `wall:K`, K its index in the scenario's walls; a body, or a wall made of
//! circles, as `body:NAME`), `x,y` the contact point \[m\], `nx,ny` the unit normal from j to i,
//! `fn` the normal force (compression positive) and `ft` the tangential force along
//! `t_hat = (-ny, nx)` \[N\], `fx,fy` the force on i exactly as the kernel applied it (j takes
//! the opposite) \[N\], `overlap` \[m\]. `i` is the grain (the smaller id of two grains; the
//! moving body of `body_wall`). Rows are sorted by `i`, then `j`. Read with
//! `pandas.read_csv`: `i` and `j` are numbers in a bed without bodies and text otherwise
//! (`df[df.kind == "grain_grain"].j.astype(int)`). The geometry is the frame's (see
//! [`regolith_engine::ContactRecord`]).

use super::csv::push_number;
use regolith_engine::contacts::ContactElement;
use regolith_engine::world::World;
use std::io;
use std::path::Path;

pub use regolith_formats::layout::CONTACT_COLUMNS;

/// Writes the contact table of `world` to `path` through a temporary name and a rename.
pub fn write_frame_contacts(path: &Path, world: &World) -> io::Result<()> {
    super::replace_file(path, contacts_csv(world).as_bytes())
}

/// The contact table of [`write_frame_contacts`] as text.
pub fn contacts_csv(world: &World) -> String {
    let contacts = world.contacts();
    let mut s = String::with_capacity(64 + 200 * contacts.len());
    s.push_str(&CONTACT_COLUMNS.join(","));
    s.push('\n');
    for c in &contacts {
        s.push_str(c.kind.name());
        for side in [c.i, c.j] {
            s.push(',');
            push_element(&mut s, world, side);
        }
        let values = [
            c.point[0],
            c.point[1],
            c.normal[0],
            c.normal[1],
            c.normal_force,
            c.tangential_force,
            c.force[0],
            c.force[1],
            c.overlap,
        ];
        for v in values {
            s.push(',');
            push_number(&mut s, v);
        }
        s.push('\n');
    }
    s
}

/// A contact side as [`contacts_csv`] names it (quoted where a body name needs it).
fn push_element(s: &mut String, world: &World, e: ContactElement) {
    match e {
        ContactElement::Grain(id) => s.push_str(&id.to_string()),
        ContactElement::Wall(k) => s.push_str(&format!("wall:{k}")),
        ContactElement::Body(k) => {
            let name = world.bodies.get(k).map_or("", |b| b.name.as_str());
            let field = format!("body:{name}");
            if field.contains([',', '"', '\n', '\r']) {
                s.push('"');
                s.push_str(&field.replace('"', "\"\""));
                s.push('"');
            } else {
                s.push_str(&field);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_engine::{Body, BodyCircle, Grain, Integrator, Wall, WorldConfig};
    use regolith_testbeds::params::table_3_2_material;

    const R: f64 = 0.002;
    const M: f64 = 4.02e-3;
    const G: f64 = 9.81;

    fn world() -> World {
        World::new(WorldConfig {
            dt: 1e-5,
            gravity: [0.0, -G],
            material: table_3_2_material(),
            integrator: Integrator::SymplecticEuler,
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

    /// The header and the rows of a CSV text as fields (read as photoelastic reads them).
    fn rows(text: &str) -> Vec<Vec<String>> {
        use regolith_formats::{Options, Table};
        let t = Table::parse("contacts.csv", text, Options::HEADER).unwrap();
        std::iter::once(t.headers)
            .chain(t.rows.into_iter().map(|r| r.fields))
            .collect()
    }

    /// Grains poured on a floor between two walls, with a fixed body circle in the bed.
    fn settled_bed(body: &str) -> World {
        let mut w = world();
        for row in 0..5 {
            for col in 0..7 {
                let x = 0.003 + col as f64 * 2.3 * R + if row % 2 == 1 { R } else { 0.0 };
                w.add_grain(grain(x, 0.004 + row as f64 * 2.3 * R));
            }
        }
        for wall in regolith_engine::walls::open_box(0.0, 0.036, 0.0, 0.05) {
            w.add_wall(wall);
        }
        let c = vec![BodyCircle {
            local: [0.0, 0.0],
            radius: R,
        }];
        w.add_body(Body::new(body, [0.018, 0.0], 1.0, 1.0, c).fixed());
        w.run(50_000).unwrap();
        w
    }

    #[test]
    fn the_tables_forces_sum_to_the_csv_frames_contact_force_of_each_grain() {
        let w = settled_bed("bump");
        let text = contacts_csv(&w);
        let table = rows(&text);
        assert_eq!(table[0], CONTACT_COLUMNS);
        assert_eq!(table.len() - 1, w.contact_count());
        let grains = rows(&super::super::csv::frame_csv(&w));
        let n = w.grain_count();
        assert_eq!(grains.len() - 1, n);
        let num = |s: &str| s.parse::<f64>().unwrap();
        let (mut sum, mut split) = (vec![[0.0f64; 2]; n], vec![[0.0f64; 2]; n]);
        let mut named = std::collections::HashSet::new();
        for r in &table[1..] {
            let v: Vec<f64> = r[3..].iter().map(|s| num(s)).collect();
            let [nx, ny, fn_, ft, fx, fy] = [v[2], v[3], v[4], v[5], v[6], v[7]];
            let f_split = [fn_ * nx - ft * ny, fn_ * ny + ft * nx];
            for (side, sign) in [(&r[1], 1.0), (&r[2], -1.0)] {
                if let Ok(id) = side.parse::<usize>() {
                    sum[id][0] += sign * fx;
                    sum[id][1] += sign * fy;
                    split[id][0] += sign * f_split[0];
                    split[id][1] += sign * f_split[1];
                } else {
                    named.insert((r[0].clone(), side.clone()));
                }
            }
        }
        let expect: std::collections::HashSet<(String, String)> = [
            ("grain_wall", "wall:0"),
            ("grain_wall", "wall:1"),
            ("grain_wall", "wall:2"),
            ("grain_body", "body:bump"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
        assert_eq!(named, expect);
        let scale = w.max_contact_force();
        for row in &grains[1..] {
            let id: usize = row[0].parse().unwrap();
            let (fx, fy) = (num(&row[7]), num(&row[8]));
            for (a, csv) in [(0, fx), (1, fy)] {
                // The same terms the kernel summed, in another order: equal to rounding.
                assert!((sum[id][a] - csv).abs() <= 1e-13 * scale, "grain {id}");
                assert!((split[id][a] - csv).abs() <= 1e-13 * scale, "grain {id}");
            }
            // At rest: the contacts hold the grain's weight.
            assert!(fx.abs() < 1e-3 * M * G && (fy - M * G).abs() < 1e-3 * M * G);
        }
    }

    #[test]
    fn one_grain_on_the_floor_has_one_row_of_its_weight() {
        let mut w = world();
        w.add_grain(grain(0.01, R));
        w.add_wall(Wall::new([-0.05, 0.0], [0.05, 0.0]));
        w.run(30_000).unwrap();
        let table = rows(&contacts_csv(&w));
        assert_eq!(table.len(), 2, "{table:?}");
        let r = &table[1];
        assert_eq!(r[..3], ["grain_wall", "0", "wall:0"]);
        let fn_: f64 = r[7].parse().unwrap();
        assert!((fn_ - M * G).abs() < 1e-9 * M * G, "{r:?}");
        assert_eq!(r[4], "0", "the contact point is on the floor");
    }

    #[test]
    fn a_body_name_with_a_comma_is_quoted() {
        let w = settled_bed("bump, \"big\"");
        let text = contacts_csv(&w);
        assert!(text.contains(",\"body:bump, \"\"big\"\"\","), "{text}");
        let table = rows(&text);
        assert!(table.iter().all(|r| r.len() == CONTACT_COLUMNS.len()));
        assert!(table.iter().any(|r| r[2] == "body:bump, \"big\""));
    }
}
