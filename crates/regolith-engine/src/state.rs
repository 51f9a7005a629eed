//! State files (ARCHITECTURE.md "State files"): the complete dynamic state of a world as
//! bytes, so that a run continues bit for bit after it is loaded into a world built the same
//! way (checkpoints and `--resume`, `start_from`, the Python `get_state`/`set_state`).
//!
//! The engine touches no files: [`StateWriter`] encodes into a `Vec<u8>`, [`StateReader`]
//! decodes from a `&[u8]`, and [`seal`]/[`open`] wrap a payload in the file envelope (magic
//! bytes, format version, length, checksum) that detects a foreign, truncated or corrupt file.
//! Every real number is stored as its IEEE bits, little-endian.

use crate::bodies::{Dof, Pivot, Schedule};
use crate::grains::ElementClass;
use crate::integrate::Integrator;
use crate::neighbor::Motion;
use crate::world::World;

/// First bytes of every state file.
pub const MAGIC: &[u8; 8] = b"RGLSTATE";
/// Version of the state format this build writes and reads; bump it whenever the encoding of
/// any section changes.
pub const FORMAT_VERSION: u32 = 4;
/// The oldest state format this build still reads (format 2 has no joint section, format 3
/// no motor work in the energy books).
pub const OLDEST_FORMAT_VERSION: u32 = 2;

/// Why a state could not be read or does not fit.
#[derive(Clone, Debug, PartialEq)]
pub struct StateError(pub String);

impl std::fmt::Display for StateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StateError {}

fn err<T>(m: impl Into<String>) -> Result<T, StateError> {
    Err(StateError(m.into()))
}

/// Encodes values in order (little-endian; lengths as u64).
#[derive(Clone, Debug, Default)]
pub struct StateWriter {
    buf: Vec<u8>,
}

impl StateWriter {
    /// An empty writer.
    pub fn new() -> Self {
        Self::default()
    }
    /// The bytes written.
    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }
    /// Bytes written so far.
    pub fn len(&self) -> usize {
        self.buf.len()
    }
    /// Whether nothing was written.
    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }
    /// One byte.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    /// A flag.
    pub fn bool(&mut self, v: bool) {
        self.buf.push(v as u8);
    }
    /// A u32.
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// A u64.
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    /// A count or index (as u64).
    pub fn usize(&mut self, v: usize) {
        self.u64(v as u64);
    }
    /// A real number, exactly (its bits).
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    /// Several real numbers of fixed count.
    pub fn f64n(&mut self, v: &[f64]) {
        v.iter().for_each(|&x| self.f64(x));
    }
    /// A length-prefixed array of reals.
    pub fn f64s(&mut self, v: &[f64]) {
        self.usize(v.len());
        self.buf.reserve(8 * v.len());
        for x in v {
            self.buf.extend_from_slice(&x.to_bits().to_le_bytes());
        }
    }
    /// A length-prefixed array of u32.
    pub fn u32s(&mut self, v: &[u32]) {
        self.usize(v.len());
        self.buf.reserve(4 * v.len());
        for x in v {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    /// Length-prefixed bytes.
    pub fn bytes(&mut self, v: &[u8]) {
        self.usize(v.len());
        self.buf.extend_from_slice(v);
    }
    /// A length-prefixed UTF-8 string.
    pub fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    /// A section marker: a reader checks it with [`StateReader::tag`], so that a state of
    /// another layout is refused naming the section instead of read as garbage.
    pub fn tag(&mut self, name: &str) {
        self.str(name);
    }
    /// An optional real.
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        if let Some(v) = v {
            self.f64(v);
        }
    }
}

/// Decodes what a [`StateWriter`] wrote, in the same order.
#[derive(Clone, Debug)]
pub struct StateReader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> StateReader<'a> {
    /// A reader of `buf`.
    pub fn new(buf: &'a [u8]) -> Self {
        StateReader { buf, pos: 0 }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], StateError> {
        if self.buf.len() - self.pos < n {
            return err(format!(
                "the state ends early (needs {n} more bytes at byte {} of {})",
                self.pos,
                self.buf.len()
            ));
        }
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }
    /// Fails unless everything was read.
    pub fn finish(&self) -> Result<(), StateError> {
        if self.remaining() != 0 {
            return err(format!(
                "{} bytes left over after the last section",
                self.remaining()
            ));
        }
        Ok(())
    }
    /// One byte.
    pub fn u8(&mut self) -> Result<u8, StateError> {
        Ok(self.take(1)?[0])
    }
    /// A flag.
    pub fn bool(&mut self) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            v => err(format!("a flag holds {v}, not 0 or 1")),
        }
    }
    /// A u32.
    pub fn u32(&mut self) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    /// A u64.
    pub fn u64(&mut self) -> Result<u64, StateError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    /// A count or index.
    pub fn usize(&mut self) -> Result<usize, StateError> {
        let v = self.u64()?;
        usize::try_from(v).or_else(|_| err(format!("a count of {v} is too large")))
    }
    /// A real number.
    pub fn f64(&mut self) -> Result<f64, StateError> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// `N` reals.
    pub fn f64n<const N: usize>(&mut self) -> Result<[f64; N], StateError> {
        let mut out = [0.0; N];
        for v in out.iter_mut() {
            *v = self.f64()?;
        }
        Ok(out)
    }
    fn count(&mut self, size: usize) -> Result<usize, StateError> {
        let n = self.usize()?;
        if n.checked_mul(size).is_none_or(|b| b > self.remaining()) {
            return err(format!(
                "an array of {n} items runs past the end of the state"
            ));
        }
        Ok(n)
    }
    /// A length-prefixed array of reals.
    pub fn f64s(&mut self) -> Result<Vec<f64>, StateError> {
        let n = self.count(8)?;
        let b = self.take(8 * n)?;
        Ok(b.chunks_exact(8)
            .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().unwrap())))
            .collect())
    }
    /// A length-prefixed array of u32.
    pub fn u32s(&mut self) -> Result<Vec<u32>, StateError> {
        let n = self.count(4)?;
        let b = self.take(4 * n)?;
        Ok(b.chunks_exact(4)
            .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
            .collect())
    }
    /// Length-prefixed bytes.
    pub fn bytes(&mut self) -> Result<&'a [u8], StateError> {
        let n = self.count(1)?;
        self.take(n)
    }
    /// A length-prefixed string.
    pub fn str(&mut self) -> Result<&'a str, StateError> {
        std::str::from_utf8(self.bytes()?).or_else(|_| err("a text is not UTF-8"))
    }
    /// Checks a section marker written by [`StateWriter::tag`].
    pub fn tag(&mut self, name: &str) -> Result<(), StateError> {
        let at = self.pos;
        match self.str() {
            Ok(t) if t == name => Ok(()),
            Ok(t) => err(format!(
                "section `{name}` expected at byte {at}, found `{t}`"
            )),
            Err(_) => err(format!("section `{name}` expected at byte {at}")),
        }
    }
    /// An optional real.
    pub fn opt_f64(&mut self) -> Result<Option<f64>, StateError> {
        Ok(if self.bool()? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    /// An array of reals that must have `n` items (`what` names it in the message).
    pub fn f64s_len(&mut self, n: usize, what: &str) -> Result<Vec<f64>, StateError> {
        let v = self.f64s()?;
        if v.len() != n {
            return err(format!("{what}: the state has {}, expected {n}", v.len()));
        }
        Ok(v)
    }
}

/// A 64-bit checksum of `b` (word-wise multiply-rotate): any change of a single word changes
/// it, so one flipped bit is always found.
pub fn checksum(b: &[u8]) -> u64 {
    const K: u64 = 0x517c_c1b7_2722_0a95;
    let mut h: u64 = 0x243f_6a88_85a3_08d3 ^ b.len() as u64;
    let mut words = b.chunks_exact(8);
    for w in &mut words {
        let w = u64::from_le_bytes(w.try_into().unwrap());
        h = (h.rotate_left(5) ^ w).wrapping_mul(K);
    }
    let rest = words.remainder();
    if !rest.is_empty() {
        let mut t = [0u8; 8];
        t[..rest.len()].copy_from_slice(rest);
        h = (h.rotate_left(5) ^ u64::from_le_bytes(t)).wrapping_mul(K);
    }
    h ^ (h >> 29)
}

/// Wraps `payload` as a state file: [`MAGIC`], [`FORMAT_VERSION`] (u32), payload length
/// (u64), the payload, then its [`checksum`] (u64).
pub fn seal(payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 28);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&checksum(payload).to_le_bytes());
    out
}

/// The payload of a state file written by [`seal`], after checking that it is one, of this
/// format version, complete and intact.
pub fn open(file: &[u8]) -> Result<&[u8], StateError> {
    if file.len() < MAGIC.len() || &file[..MAGIC.len()] != MAGIC {
        if MAGIC.starts_with(file) {
            return err("truncated (shorter than its header)");
        }
        return err("not a regolith state file (wrong magic bytes)");
    }
    if file.len() < 20 {
        return err("truncated (shorter than its header)");
    }
    let version = u32::from_le_bytes(file[8..12].try_into().unwrap());
    if !(OLDEST_FORMAT_VERSION..=FORMAT_VERSION).contains(&version) {
        return err(format!(
            "state format version {version}, this regolith reads versions \
             {OLDEST_FORMAT_VERSION} to {FORMAT_VERSION}"
        ));
    }
    let len = u64::from_le_bytes(file[12..20].try_into().unwrap());
    let have = (file.len() - 20) as u64;
    if have < len.saturating_add(8) {
        return err(format!(
            "truncated ({} of {} bytes)",
            file.len(),
            len.saturating_add(28)
        ));
    }
    if have > len + 8 {
        return err(format!(
            "corrupt ({} bytes after the end of the state)",
            have - len - 8
        ));
    }
    let payload = &file[20..20 + len as usize];
    let stored = u64::from_le_bytes(file[20 + len as usize..].try_into().unwrap());
    if checksum(payload) != stored {
        return err("corrupt (checksum mismatch)");
    }
    Ok(payload)
}

fn class_of(v: u8) -> Result<ElementClass, StateError> {
    Ok(match v {
        0 => ElementClass::Grain,
        1 => ElementClass::Wall,
        2 => ElementClass::Body,
        _ => return err(format!("unknown element class {v}")),
    })
}

fn write_dof(w: &mut StateWriter, d: &Dof) {
    match d {
        Dof::Free => w.u8(0),
        Dof::Prescribed(s) => {
            w.u8(1);
            w.usize(s.points.len());
            for &(t, v) in &s.points {
                w.f64(t);
                w.f64(v);
            }
        }
    }
}

fn read_dof(r: &mut StateReader) -> Result<Dof, StateError> {
    Ok(match r.u8()? {
        0 => Dof::Free,
        1 => {
            let n = r.count(16)?;
            let mut points = Vec::with_capacity(n);
            for _ in 0..n {
                points.push((r.f64()?, r.f64()?));
            }
            Dof::Prescribed(Schedule { points })
        }
        v => return err(format!("unknown body motion {v}")),
    })
}

fn check_count(what: &str, state: usize, world: usize) -> Result<(), StateError> {
    if state != world {
        return err(format!(
            "the state has {state} {what}, this scenario's world {world}"
        ));
    }
    Ok(())
}

impl World {
    /// Writes the complete dynamic state: time and step count, every element (in storage
    /// order, with ids), bodies (pose, velocities, motion, loads), walls, the neighbour and
    /// wall contact lists with their history and reference positions, the integrator's
    /// per-grain state, energy accounting, the drives' state and the bookkeeping that decides
    /// the next neighbour build. The static set-up (material, walls' geometry, body circles,
    /// drives themselves) is the world's builder's: [`World::load_state`] loads into a world
    /// built the same way.
    pub fn save_state(&self, w: &mut StateWriter) {
        w.tag("world");
        let g = &self.grains;
        w.usize(g.len());
        w.usize(g.n_free);
        w.usize(self.bodies.len());
        w.usize(self.walls.len());
        w.usize(self.drives.len());
        w.str(self.integrator.name());
        w.f64(self.dt);
        w.f64n(&self.gravity);
        w.f64(self.time);
        w.u64(self.steps);
        w.tag("grains");
        for v in [
            &g.x,
            &g.y,
            &g.vx,
            &g.vy,
            &g.omega,
            &g.fx,
            &g.fy,
            &g.torque,
            &g.radius,
            &g.mass,
            &g.inv_mass,
            &g.inv_inertia,
        ] {
            w.f64s(v);
        }
        w.bytes(&g.class.iter().map(|&c| c as u8).collect::<Vec<u8>>());
        w.u32s(&g.id);
        w.tag("bodies");
        for b in &self.bodies {
            w.usize(b.circles.len());
            w.usize(b.first_element);
            w.f64n(&b.pos);
            w.f64(b.angle);
            w.f64n(&b.vel);
            w.f64(b.omega);
            w.f64(b.mass);
            w.f64(b.inertia);
            for d in &b.motion {
                write_dof(w, d);
            }
            w.bool(b.gravity);
            w.f64n(&b.applied_force);
            w.f64(b.applied_torque);
            w.f64n(&b.contact_force);
            w.f64(b.contact_torque);
            w.u8(b.class as u8);
            w.bool(b.pivot.is_some());
            if let Some(p) = &b.pivot {
                w.f64n(&p.point);
                w.f64n(&p.arm);
                w.f64(p.angle0);
                w.f64(p.t0);
            }
        }
        w.tag("walls");
        for wall in &self.walls {
            w.f64n(&wall.a);
            w.f64n(&wall.b);
            w.opt_f64(wall.remove_at);
            w.bool(wall.active);
            w.f64n(&wall.load);
        }
        w.tag("neighbors");
        let nb = &self.neighbors;
        w.f64(nb.skin);
        w.usize(nb.reorder_every);
        w.usize(nb.rebuilds);
        let p = &nb.pairs;
        w.u32s(&p.i);
        w.u32s(&p.j);
        w.u32s(&p.pair_start);
        w.bytes(&p.kind);
        w.f64s(&p.spring_t);
        w.f64s(&p.spring_r);
        // The format keeps one array per quantity.
        for lane in 0..3 {
            w.f64s(&p.force.iter().map(|f| f[lane]).collect::<Vec<f64>>());
        }
        w.f64s(&p.roll);
        w.u32s(&p.slot_start);
        w.u32s(&p.slots);
        let c = &nb.walls;
        w.u32s(&c.start);
        w.u32s(&c.grain);
        w.u32s(&c.wall);
        for v in [&c.spring_t, &c.spring_r, &c.normal, &c.fx, &c.fy] {
            w.f64s(v);
        }
        w.f64s(&nb.x_ref);
        w.f64s(&nb.y_ref);
        w.tag("bookkeeping");
        w.f64(self.pending_motion.max_d2);
        w.f64n(&self.pending_motion.bounds);
        w.f64n(&self.domain);
        w.bool(self.built);
        w.bool(self.start_speed.is_some());
        if let Some((v, name)) = &self.start_speed {
            w.f64(*v);
            w.str(name);
        }
        w.tag("integrator");
        if let Integrator::Gear(s) = &self.integrator {
            s.save_state(w);
        }
        w.tag("energy");
        w.bool(self.energy.is_some());
        if let Some(t) = &self.energy {
            t.save_state(w);
        }
        w.tag("drives");
        for d in &self.drives {
            d.save_state(w);
        }
        self.multibody.save_state(w);
        w.tag("end of world");
    }

    /// Loads a state written by [`World::save_state`] into this world, which must have been
    /// built the same way (same elements, bodies, walls, drives, integrator and time step);
    /// a difference is refused naming it, and leaves this world unchanged only in the checks
    /// before the first array is replaced (callers discard a world whose load failed).
    pub fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.tag("world")?;
        let n = r.usize()?;
        check_count("elements (grains and body circles)", n, self.grains.len())?;
        let n_free = r.usize()?;
        check_count("free grains", n_free, self.grains.n_free)?;
        check_count("bodies", r.usize()?, self.bodies.len())?;
        check_count("walls", r.usize()?, self.walls.len())?;
        check_count("drives", r.usize()?, self.drives.len())?;
        let integ = r.str()?;
        if integ != self.integrator.name() {
            return err(format!(
                "the state's integrator is {integ}, this scenario's {}",
                self.integrator.name()
            ));
        }
        let dt = r.f64()?;
        if dt.to_bits() != self.dt.to_bits() {
            return err(format!(
                "the state's dt is {dt:e} s, this scenario's {:e} s",
                self.dt
            ));
        }
        let gravity = r.f64n::<2>()?;
        if gravity.map(f64::to_bits) != self.gravity.map(f64::to_bits) {
            return err(format!(
                "the state's gravity is {gravity:?}, this scenario's {:?}",
                self.gravity
            ));
        }
        self.time = r.f64()?;
        self.steps = r.u64()?;
        r.tag("grains")?;
        let names = [
            "x",
            "y",
            "vx",
            "vy",
            "omega",
            "fx",
            "fy",
            "torque",
            "radius",
            "mass",
            "inv_mass",
            "inv_inertia",
        ];
        let mut arrays = Vec::with_capacity(names.len());
        for name in names {
            arrays.push(r.f64s_len(n, &format!("grain {name}"))?);
        }
        let classes = r.bytes()?;
        check_count("element classes", classes.len(), n)?;
        let class = classes
            .iter()
            .map(|&c| class_of(c))
            .collect::<Result<Vec<_>, _>>()?;
        let id = r.u32s()?;
        check_count("element ids", id.len(), n)?;
        let g = &mut self.grains;
        let mut it = arrays.into_iter();
        for v in [
            &mut g.x,
            &mut g.y,
            &mut g.vx,
            &mut g.vy,
            &mut g.omega,
            &mut g.fx,
            &mut g.fy,
            &mut g.torque,
            &mut g.radius,
            &mut g.mass,
            &mut g.inv_mass,
            &mut g.inv_inertia,
        ] {
            *v = it.next().expect("one array per name");
        }
        g.class = class;
        g.id = id;
        r.tag("bodies")?;
        for (k, b) in self.bodies.iter_mut().enumerate() {
            check_count(
                &format!("circles of body {k} ({})", b.name),
                r.usize()?,
                b.circles.len(),
            )?;
            b.first_element = r.usize()?;
            b.pos = r.f64n()?;
            b.angle = r.f64()?;
            b.vel = r.f64n()?;
            b.omega = r.f64()?;
            b.mass = r.f64()?;
            b.inertia = r.f64()?;
            for d in b.motion.iter_mut() {
                *d = read_dof(r)?;
            }
            b.gravity = r.bool()?;
            b.applied_force = r.f64n()?;
            b.applied_torque = r.f64()?;
            b.contact_force = r.f64n()?;
            b.contact_torque = r.f64()?;
            b.class = class_of(r.u8()?)?;
            b.pivot = if r.bool()? {
                Some(Pivot {
                    point: r.f64n()?,
                    arm: r.f64n()?,
                    angle0: r.f64()?,
                    t0: r.f64()?,
                })
            } else {
                None
            };
        }
        r.tag("walls")?;
        for wall in self.walls.iter_mut() {
            wall.a = r.f64n()?;
            wall.b = r.f64n()?;
            wall.remove_at = r.opt_f64()?;
            wall.active = r.bool()?;
            wall.load = r.f64n()?;
        }
        r.tag("neighbors")?;
        let nb = &mut self.neighbors;
        nb.skin = r.f64()?;
        nb.reorder_every = r.usize()?;
        nb.rebuilds = r.usize()?;
        let p = &mut nb.pairs;
        p.i = r.u32s()?;
        p.j = r.u32s()?;
        p.pair_start = r.u32s()?;
        p.kind = r.bytes()?.to_vec();
        p.spring_t = r.f64s()?;
        p.spring_r = r.f64s()?;
        let (fx, fy, lever) = (r.f64s()?, r.f64s()?, r.f64s()?);
        p.roll = r.f64s()?;
        p.slot_start = r.u32s()?;
        p.slots = r.u32s()?;
        let m = p.i.len();
        for (what, len) in [
            ("pair j", p.j.len()),
            ("pair kind", p.kind.len()),
            ("pair spring_t", p.spring_t.len()),
            ("pair spring_r", p.spring_r.len()),
            ("pair fx", fx.len()),
            ("pair fy", fy.len()),
            ("pair lever", lever.len()),
        ] {
            check_count(what, len, m)?;
        }
        p.force = (0..m).map(|k| [fx[k], fy[k], lever[k]]).collect();
        let c = &mut nb.walls;
        c.start = r.u32s()?;
        c.grain = r.u32s()?;
        c.wall = r.u32s()?;
        for v in [
            &mut c.spring_t,
            &mut c.spring_r,
            &mut c.normal,
            &mut c.fx,
            &mut c.fy,
        ] {
            *v = r.f64s()?;
        }
        let m = c.grain.len();
        for (what, len) in [
            ("wall contact wall", c.wall.len()),
            ("wall contact spring_t", c.spring_t.len()),
            ("wall contact spring_r", c.spring_r.len()),
            ("wall contact normal", c.normal.len()),
            ("wall contact fx", c.fx.len()),
            ("wall contact fy", c.fy.len()),
        ] {
            check_count(what, len, m)?;
        }
        if c.wall.iter().any(|&w| w as usize >= self.walls.len())
            || c.grain.iter().any(|&e| e as usize >= n)
            || p.i.iter().chain(&p.j).any(|&e| e as usize >= n)
        {
            return err("a contact names an element or wall the world does not have");
        }
        nb.x_ref = r.f64s()?;
        nb.y_ref = r.f64s()?;
        r.tag("bookkeeping")?;
        self.pending_motion = Motion {
            max_d2: r.f64()?,
            bounds: r.f64n()?,
        };
        self.domain = r.f64n()?;
        self.built = r.bool()?;
        self.start_speed = if r.bool()? {
            Some((r.f64()?, r.str()?.to_string()))
        } else {
            None
        };
        r.tag("integrator")?;
        if let Integrator::Gear(s) = &mut self.integrator {
            s.load_state(r, n_free)?;
        }
        r.tag("energy")?;
        self.energy = if r.bool()? {
            let mut t = Box::<crate::energy::Tracker>::default();
            t.load_state(r)?;
            Some(t)
        } else {
            None
        };
        r.tag("drives")?;
        for d in self.drives.iter_mut() {
            d.load_state(r)?;
        }
        self.multibody.load_state(r)?;
        r.tag("end of world")?;
        self.neighbors.size_split = self.size_split();
        Ok(())
    }
}

impl World {
    /// Takes the free grains of a state written by [`World::save_state`] (position, velocity,
    /// spin, radius, mass, inertia, identity) in place of this world's, which must have as many
    /// and must not have stepped yet; bodies, walls and everything else stay this world's, and
    /// contacts start afresh (their history is not taken). `r` is read up to the end of the
    /// state's grain arrays.
    pub fn take_free_grains(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        if self.built {
            return err("grains can be taken from a state only before the first step");
        }
        r.tag("world")?;
        let n = r.usize()?;
        let n_free = r.usize()?;
        check_count("free grains", n_free, self.grains.n_free)?;
        for _ in 0..3 {
            r.usize()?;
        }
        r.str()?;
        // dt, gravity, time; steps.
        for _ in 0..4 {
            r.f64()?;
        }
        r.u64()?;
        r.tag("grains")?;
        let mut arrays = Vec::new();
        for name in [
            "x",
            "y",
            "vx",
            "vy",
            "omega",
            "fx",
            "fy",
            "torque",
            "radius",
            "mass",
            "inv_mass",
            "inv_inertia",
        ] {
            arrays.push(r.f64s_len(n, &format!("grain {name}"))?);
        }
        let classes = r.bytes()?;
        let id = r.u32s()?;
        check_count("element ids", id.len(), n)?;
        check_count("element classes", classes.len(), n)?;
        if id[..n_free].iter().any(|&i| i as usize >= n_free) {
            return err("a free grain of the state has an id beyond the free grains");
        }
        let g = &mut self.grains;
        let targets = [
            &mut g.x,
            &mut g.y,
            &mut g.vx,
            &mut g.vy,
            &mut g.omega,
            &mut g.fx,
            &mut g.fy,
            &mut g.torque,
            &mut g.radius,
            &mut g.mass,
            &mut g.inv_mass,
            &mut g.inv_inertia,
        ];
        for (k, (t, a)) in targets.into_iter().zip(arrays).enumerate() {
            // Forces are of the state's last evaluation, with its bodies: start from zero.
            if (5..8).contains(&k) {
                t[..n_free].iter_mut().for_each(|v| *v = 0.0);
            } else {
                t[..n_free].copy_from_slice(&a[..n_free]);
            }
        }
        g.id[..n_free].copy_from_slice(&id[..n_free]);
        for (c, &v) in g.class[..n_free].iter_mut().zip(&classes[..n_free]) {
            *c = class_of(v)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
