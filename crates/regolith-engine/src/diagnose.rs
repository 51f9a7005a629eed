//! Why a run blew up, read from the state at the failure: a load too large for the contact
//! stiffness, a body or grain too fast for its contacts, grains pushed through each other.
//! [`crate::World`] asks only when dt is within the stable step, so that a failed run is not
//! blamed on dt by default (a soft K_n, a huge gravity or load, a huge velocity are not cured
//! by a smaller step).

use crate::grains::ElementClass;
use crate::world::World;

/// Earth's gravity [m/s^2]: a gravity this many times larger is called huge.
const EARTH_G: f64 = 9.81;
/// Gravity above this many times Earth's is named as the cause rather than the stiffness.
const HUGE_GRAVITY: f64 = 10.0;
/// A grain's own weight compressing a contact by more than this fraction of its radius: the
/// stiffness cannot hold the bed up (Table 3.2 grains on Earth: 0.002).
const WEIGHT_SQUASH: f64 = 0.5;
/// A body's applied load needing more than this many contacts, each compressed by a full
/// radius, to carry it (the Table 3.3 wheel's load and traction: about 1).
const LOAD_CONTACTS: f64 = 10.0;
/// Overlap, in radii of the smaller element, that means elements passed through each other.
const DEEP_OVERLAP: f64 = 0.5;

/// The likely cause of a blow-up of `w`, in words, or `None` when the state names none.
pub(crate) fn likely_cause(w: &World) -> Option<String> {
    body_load(w)
        .or_else(|| body_speed(w))
        .or_else(|| weight(w))
        .or_else(|| start_speed(w))
        .or_else(|| speed(w))
        .or_else(|| overlap(w))
}

/// Normal contact stiffness of an element of radius `r` with its like [N/m].
fn stiffness(w: &World, r: f64) -> f64 {
    w.material.model.stiffness_for_dt(0.5 * r)
}

/// The speed at which an element of mass `m` and radius `r` runs through a contact: a
/// head-on contact stops it within v sqrt(m/K_n), which then exceeds its radius [m/s].
pub(crate) fn passing_speed(w: &World, m: f64, r: f64) -> f64 {
    r * (stiffness(w, r) / m).sqrt()
}

/// The lowest passing speed of the free grains (of the moving bodies without grains) [m/s].
fn grain_passing_speed(w: &World) -> f64 {
    let g = &w.grains;
    (0..g.n_free)
        .map(|i| passing_speed(w, g.mass[i], g.radius[i]))
        .fold(f64::INFINITY, f64::min)
}

/// Name of element `k` for a message: `grain ID` or `body \`NAME\``.
pub(crate) fn element_name(w: &World, k: usize) -> String {
    if k < w.grains.n_free {
        return format!("grain {}", w.grains.id.get(k).copied().unwrap_or(k as u32));
    }
    match w.bodies.iter().find(|b| b.elements().contains(&k)) {
        Some(b) => format!("body `{}`", b.name),
        None => format!("element {k}"),
    }
}

/// The fastest element of `w`: (speed [m/s], index), free grains and body circles alike.
pub(crate) fn fastest(w: &World, range: std::ops::Range<usize>) -> Option<(f64, usize)> {
    let g = &w.grains;
    range
        .map(|k| (g.vx[k].hypot(g.vy[k]), k))
        .filter(|(v, _)| v.is_finite())
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// A body whose applied force (and weight) is more than [`LOAD_CONTACTS`] contacts compressed
/// by a full radius can carry.
fn body_load(w: &World) -> Option<String> {
    w.bodies.iter().filter(|b| !b.is_kinematic()).find_map(|b| {
        let rc = b
            .circles
            .iter()
            .map(|c| c.radius)
            .fold(f64::INFINITY, f64::min);
        let weight = if b.gravity { b.mass } else { 0.0 };
        let f = [
            b.applied_force[0] + weight * w.gravity[0],
            b.applied_force[1] + weight * w.gravity[1],
        ];
        let per_contact = stiffness(w, rc) * rc;
        let contacts = f[0].hypot(f[1]) / per_contact;
        (contacts > LOAD_CONTACTS).then(|| {
            format!(
                "a huge load: body `{}` carries an applied force of [{:.4e}, {:.4e}] N \
                     (traction and vertical load), as much as {contacts:.0} contacts \
                     compressed by a full radius ({per_contact:.3e} N each at K_n = {:.3e} \
                     N/m) hold; it pushes the grains through each other and the walls: lower \
                     the load or raise the stiffness",
                b.name,
                f[0],
                f[1],
                stiffness(w, rc)
            )
        })
    })
}

/// A body moving its circles faster than the grains' passing speed.
fn body_speed(w: &World) -> Option<String> {
    let limit = grain_passing_speed(w);
    w.bodies.iter().find_map(|b| {
        let (v, _) = fastest(w, b.elements())?;
        (v > limit).then(|| {
            format!(
                "a huge velocity: body `{}` moves its circles at {v:.4e} m/s, faster than the \
                 {limit:.3e} m/s at which a grain runs through a contact of this stiffness: \
                 lower its velocity (or angular velocity)",
                b.name
            )
        })
    })
}

/// Gravity whose weight alone compresses a grain's contact by [`WEIGHT_SQUASH`] radii, or
/// more than [`HUGE_GRAVITY`] times Earth's (which flings grains however stiff they are).
fn weight(w: &World) -> Option<String> {
    let g = &w.grains;
    let gmag = w.gravity[0].hypot(w.gravity[1]);
    let (ratio, i) = (0..g.n_free)
        .map(|i| {
            (
                g.mass[i] * gmag / (stiffness(w, g.radius[i]) * g.radius[i]),
                i,
            )
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))?;
    let huge = gmag > HUGE_GRAVITY * EARTH_G;
    if ratio <= WEIGHT_SQUASH && !huge {
        return None;
    }
    let k = stiffness(w, g.radius[i]);
    let squash = format!(
        "a grain's weight m |g| = {:.3e} N compresses a contact by m |g| / K_n = {:.3e} m, \
         {ratio:.3} times its radius",
        g.mass[i] * gmag,
        g.mass[i] * gmag / k
    );
    Some(if huge {
        format!(
            "a huge gravity: |gravity| = {gmag:.4e} m/s^2 is {:.0} times Earth's; {squash}; \
             lower the gravity or raise the stiffness",
            gmag / EARTH_G
        )
    } else {
        format!(
            "the contact stiffness K_n = {k:.4e} N/m is too soft for gravity: \
             {squash}, so the grains sink through each other and the floor; raise the stiffness"
        )
    })
}

/// A grain that started faster than it can be stopped by a contact.
fn start_speed(w: &World) -> Option<String> {
    let (v, name) = w.start_speed.clone()?;
    let limit = grain_passing_speed(w);
    (v > limit).then(|| {
        format!(
            "a huge initial velocity: {name} starts at {v:.4e} m/s, faster than the {limit:.3e} \
             m/s at which a grain runs through a contact of this stiffness: lower the initial \
             velocities"
        )
    })
}

/// A grain that became faster than it can be stopped by a contact.
fn speed(w: &World) -> Option<String> {
    let (v, k) = fastest(w, 0..w.grains.n_free)?;
    let limit = grain_passing_speed(w);
    (v > limit).then(|| {
        format!(
            "a huge velocity or load: {} moves at {v:.4e} m/s, faster than the {limit:.3e} m/s \
             at which a grain runs through a contact of this stiffness (a load or drive flung \
             it)",
            element_name(w, k)
        )
    })
}

/// Elements pushed through each other: an overlap of more than [`DEEP_OVERLAP`] radii.
fn overlap(w: &World) -> Option<String> {
    let g = &w.grains;
    let p = &w.neighbors.pairs;
    let pairs = p.i.iter().zip(&p.j).map(|(&i, &j)| {
        let (i, j) = (i as usize, j as usize);
        let d = (g.x[i] - g.x[j]).hypot(g.y[i] - g.y[j]);
        (g.radius[i] + g.radius[j] - d) / g.radius[i].min(g.radius[j])
    });
    let wc = &w.neighbors.walls;
    let walls = wc.grain.iter().zip(&wc.wall).filter_map(|(&i, &k)| {
        let (i, wall) = (i as usize, w.walls.get(k as usize)?);
        Some((g.radius[i] - wall.distance([g.x[i], g.y[i]])) / g.radius[i])
    });
    let deepest = pairs
        .chain(walls)
        .filter(|o| o.is_finite())
        .fold(0.0, f64::max);
    let radii = |grains_only: bool| {
        (0..g.len())
            .filter(|&k| !grains_only || g.class[k] == ElementClass::Grain)
            .map(|k| g.radius[k])
            .fold(f64::INFINITY, f64::min)
    };
    let rmin = Some(radii(true))
        .filter(|r| r.is_finite())
        .unwrap_or_else(|| radii(false));
    (deepest > DEEP_OVERLAP).then(|| {
        format!(
            "grains pushed through each other or a wall (overlap up to {deepest:.3} of a \
             radius): the contact stiffness K_n = {:.4e} N/m is too soft for the load; raise \
             the stiffness or lower the load",
            stiffness(w, rmin)
        )
    })
}
