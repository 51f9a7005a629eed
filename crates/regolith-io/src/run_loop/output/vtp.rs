//! ParaView frames (sampling stage): one VTK XML PolyData file (`.vtp`) per frame and a
//! time-stamped collection (`frames.pvd`) that lists them.
//!
//! A frame holds one point per element: the free grains in original-id order (point k is
//! grain id k), then the circles of the bodies in element order. Point data: `id`,
//! `element_class` (0 grain, 1 wall circle, 2 body circle), `body` (-1 for grains), `radius`,
//! `velocity`, `spin`, `total_force` (contact force plus weight; body circles: contact force),
//! `contact_force` (resultant of the contact forces), `contact_force_magnitude`, `stress`
//! (`xx, yy, xy` of the grain's contact stress, compression positive, see
//! [`regolith_testbeds::observe::chains`]) and `contact_force_sum` (the sum of the magnitudes of the
//! element's contact forces, walls included: a grain at rest under its neighbours' weight
//! shows what it carries, where the resultant shows only its own weight). The contact network is one line per touching pair, with cell
//! data `normal_force` (compression positive) and `tangential_force` \[N\]. Field data: `TIME`
//! \[s\] (simulated time), `DRIVE_TIME` \[s\] (time since the drive phase started, the time base
//! of the scenario's `timeseries.csv`; see [`super::frames`]), `body_pose` (x, y, angle), `body_velocity` (vx, vy, omega), `body_contact_force` (fx,
//! fy, torque) per body, and `walls` (x0, y0, x1, y1 of each active analytic wall).
//!
//! Arrays are raw binary in an appended block (header UInt64 byte counts, little-endian):
//! a 10,800-grain frame is about 1.3 MB and is written in milliseconds.

use regolith_engine::world::World;
use regolith_testbeds::observe::chains::stress_tensors;
use std::io;
use std::path::Path;

/// One array of the appended block.
struct Array {
    name: &'static str,
    vtk_type: &'static str,
    components: usize,
    tuples: usize,
    bytes: Vec<u8>,
}

fn f64s(name: &'static str, components: usize, v: &[f64]) -> Array {
    let mut bytes = Vec::with_capacity(8 * v.len());
    for x in v {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    Array {
        name,
        vtk_type: "Float64",
        components,
        tuples: v.len() / components.max(1),
        bytes,
    }
}

fn f32s(name: &'static str, components: usize, v: &[f64]) -> Array {
    let mut bytes = Vec::with_capacity(4 * v.len());
    for x in v {
        bytes.extend_from_slice(&(*x as f32).to_le_bytes());
    }
    Array {
        name,
        vtk_type: "Float32",
        components,
        tuples: v.len() / components.max(1),
        bytes,
    }
}

fn i32s(name: &'static str, v: &[i32]) -> Array {
    let mut bytes = Vec::with_capacity(4 * v.len());
    for x in v {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    Array {
        name,
        vtk_type: "Int32",
        components: 1,
        tuples: v.len(),
        bytes,
    }
}

fn u8s(name: &'static str, v: Vec<u8>) -> Array {
    Array {
        name,
        vtk_type: "UInt8",
        components: 1,
        tuples: v.len(),
        bytes: v,
    }
}

/// Builds the XML header and the appended block.
struct Doc {
    xml: String,
    appended: Vec<u8>,
}

impl Doc {
    fn array(&mut self, indent: &str, a: Array, field: bool) {
        use std::fmt::Write as _;
        let _ = write!(
            self.xml,
            "{indent}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
            a.vtk_type, a.name, a.components
        );
        if field {
            let _ = write!(self.xml, " NumberOfTuples=\"{}\"", a.tuples);
        }
        let _ = writeln!(
            self.xml,
            " format=\"appended\" offset=\"{}\"/>",
            self.appended.len()
        );
        self.appended
            .extend_from_slice(&(a.bytes.len() as u64).to_le_bytes());
        self.appended.extend_from_slice(&a.bytes);
    }
}

/// Point index of element `e`: free grains by original id, body circles after them.
fn point_index(world: &World) -> Vec<u32> {
    let g = &world.grains;
    (0..g.len())
        .map(|e| if e < g.n_free { g.id[e] } else { e as u32 })
        .collect()
}

/// Sum of the contact-force magnitudes of each element (grain-grain, grain-body and
/// analytic-wall contacts), by element index \[N\].
pub fn contact_force_sums(world: &World) -> Vec<f64> {
    let p = &world.neighbors.pairs;
    let mut sum = vec![0.0f64; world.grains.len()];
    for k in 0..p.i.len() {
        let m = p.fx(k).hypot(p.fy(k));
        sum[p.i[k] as usize] += m;
        sum[p.j[k] as usize] += m;
    }
    let wc = &world.neighbors.walls;
    for k in 0..wc.grain.len() {
        sum[wc.grain[k] as usize] += wc.fx[k].hypot(wc.fy[k]);
    }
    sum
}

/// The `.vtp` file of the current state of `world`, as bytes, for a run without a drive
/// phase (`DRIVE_TIME` = `TIME`).
pub fn frame_vtp(world: &World) -> Vec<u8> {
    frame_vtp_at(world, world.time)
}

/// The `.vtp` file of the current state of `world`, `drive_time` \[s\] since the drive phase
/// started (NaN: not started), as bytes.
pub fn frame_vtp_at(world: &World, drive_time: f64) -> Vec<u8> {
    let g = &world.grains;
    let n = g.len();
    let point = point_index(world);
    let mut order = vec![0usize; n];
    for (e, &p) in point.iter().enumerate() {
        order[p as usize] = e;
    }
    let mut body_of = vec![-1i32; n];
    for (b, body) in world.bodies.iter().enumerate() {
        for e in body.elements() {
            if e < n {
                body_of[e] = b as i32;
            }
        }
    }
    let stress = stress_tensors(world);
    let sums = contact_force_sums(world);
    let mut pos = Vec::with_capacity(3 * n);
    let mut vel = Vec::with_capacity(3 * n);
    let mut total = Vec::with_capacity(3 * n);
    let mut contact = Vec::with_capacity(3 * n);
    let mut mag = Vec::with_capacity(n);
    let mut radius = Vec::with_capacity(n);
    let mut spin = Vec::with_capacity(n);
    let mut sig = Vec::with_capacity(3 * n);
    let mut sum = Vec::with_capacity(n);
    let mut ids = Vec::with_capacity(n);
    let mut class = Vec::with_capacity(n);
    let mut body = Vec::with_capacity(n);
    for &e in &order {
        let (fx, fy) = (g.fx[e], g.fy[e]);
        pos.extend_from_slice(&[g.x[e], g.y[e], 0.0]);
        vel.extend_from_slice(&[g.vx[e], g.vy[e], 0.0]);
        contact.extend_from_slice(&[fx, fy, 0.0]);
        if e < g.n_free {
            let m = g.mass[e];
            total.extend_from_slice(&[fx + m * world.gravity[0], fy + m * world.gravity[1], 0.0]);
        } else {
            total.extend_from_slice(&[fx, fy, 0.0]);
        }
        mag.push((fx * fx + fy * fy).sqrt());
        radius.push(g.radius[e]);
        spin.push(g.omega[e]);
        sig.extend_from_slice(&stress[e]);
        sum.push(sums[e]);
        ids.push(if e < g.n_free {
            g.id[e] as i32
        } else {
            e as i32
        });
        class.push(g.class[e] as u8);
        body.push(body_of[e]);
    }
    // Contact network: touching pairs, normal along the line of centres (j to i).
    let p = &world.neighbors.pairs;
    let mut conn = Vec::new();
    let mut normal = Vec::new();
    let mut tangential = Vec::new();
    for k in 0..p.i.len() {
        let (fx, fy) = (p.fx(k), p.fy(k));
        if fx == 0.0 && fy == 0.0 {
            continue;
        }
        let (i, j) = (p.i[k] as usize, p.j[k] as usize);
        let (dx, dy) = (g.x[i] - g.x[j], g.y[i] - g.y[j]);
        let d = (dx * dx + dy * dy).sqrt().max(1e-300);
        let (nx, ny) = (dx / d, dy / d);
        conn.push(point[i] as i32);
        conn.push(point[j] as i32);
        normal.push(fx * nx + fy * ny);
        tangential.push(-fx * ny + fy * nx);
    }
    let lines = normal.len();
    let offsets: Vec<i32> = (1..=lines).map(|k| 2 * k as i32).collect();

    let mut doc = Doc {
        xml: String::with_capacity(4096),
        appended: Vec::with_capacity(64 * n + 24 * lines + 1024),
    };
    doc.xml.push_str(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PolyData>\n    <FieldData>\n",
    );
    let ind = "      ";
    doc.array(ind, f64s("TIME", 1, &[world.time]), true);
    doc.array(ind, f64s("DRIVE_TIME", 1, &[drive_time]), true);
    if !world.bodies.is_empty() {
        let pose: Vec<f64> = world
            .bodies
            .iter()
            .flat_map(|b| [b.pos[0], b.pos[1], b.angle])
            .collect();
        let bv: Vec<f64> = world
            .bodies
            .iter()
            .flat_map(|b| [b.vel[0], b.vel[1], b.omega])
            .collect();
        let bf: Vec<f64> = world
            .bodies
            .iter()
            .flat_map(|b| [b.contact_force[0], b.contact_force[1], b.contact_torque])
            .collect();
        doc.array(ind, f64s("body_pose", 3, &pose), true);
        doc.array(ind, f64s("body_velocity", 3, &bv), true);
        doc.array(ind, f64s("body_contact_force", 3, &bf), true);
    }
    let walls: Vec<f64> = world
        .walls
        .iter()
        .filter(|w| w.active)
        .flat_map(|w| [w.a[0], w.a[1], w.b[0], w.b[1]])
        .collect();
    if !walls.is_empty() {
        doc.array(ind, f64s("walls", 4, &walls), true);
    }
    doc.xml.push_str("    </FieldData>\n");
    doc.xml.push_str(&format!(
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{lines}\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
    ));
    doc.xml.push_str(
        "      <PointData Scalars=\"contact_force_magnitude\" Vectors=\"contact_force\">\n",
    );
    let ind = "        ";
    doc.array(ind, i32s("id", &ids), false);
    doc.array(ind, u8s("element_class", class), false);
    doc.array(ind, i32s("body", &body), false);
    doc.array(ind, f32s("radius", 1, &radius), false);
    doc.array(ind, f32s("velocity", 3, &vel), false);
    doc.array(ind, f32s("spin", 1, &spin), false);
    doc.array(ind, f32s("total_force", 3, &total), false);
    doc.array(ind, f32s("contact_force", 3, &contact), false);
    doc.array(ind, f32s("contact_force_magnitude", 1, &mag), false);
    doc.array(ind, f32s("stress", 3, &sig), false);
    doc.array(ind, f32s("contact_force_sum", 1, &sum), false);
    doc.xml.push_str("      </PointData>\n");
    if lines > 0 {
        doc.xml
            .push_str("      <CellData Scalars=\"normal_force\">\n");
        doc.array(ind, f32s("normal_force", 1, &normal), false);
        doc.array(ind, f32s("tangential_force", 1, &tangential), false);
        doc.xml.push_str("      </CellData>\n");
    }
    doc.xml.push_str("      <Points>\n");
    doc.array(ind, f64s("Points", 3, &pos), false);
    doc.xml.push_str("      </Points>\n");
    if lines > 0 {
        doc.xml.push_str("      <Lines>\n");
        doc.array(ind, i32s("connectivity", &conn), false);
        doc.array(ind, i32s("offsets", &offsets), false);
        doc.xml.push_str("      </Lines>\n");
    }
    doc.xml
        .push_str("    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _");
    let mut out = doc.xml.into_bytes();
    out.extend_from_slice(&doc.appended);
    out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    out
}

/// Writes the `.vtp` frame of `world`, `drive_time` \[s\] into the drive, to `path` (through a
/// temporary name and a rename).
pub fn write_frame_vtp(path: &Path, world: &World, drive_time: f64) -> io::Result<()> {
    super::replace_file(path, &frame_vtp_at(world, drive_time))
}

/// The ParaView collection listing `frames` (time \[s\], file name relative to the
/// collection's directory).
pub fn pvd(frames: &[(f64, String)]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}
