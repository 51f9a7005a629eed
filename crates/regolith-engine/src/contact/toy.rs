//! `toy`: a law that exists only in the engine's tests, to show what a new law with new
//! parameters costs: this file plus one line in the registry (`contact_laws!` in
//! [`super`]). A frictionless spring of stiffness `k_toy`: F_n = max(0, k_toy d - C_n d').

use super::{ContactLaw, Damping, LawKey, LawParams, LawRange, NormalResponse};

/// Its one key, new to the registry.
const KEYS: &[LawKey] = &[LawKey {
    name: "k_toy",
    unit: "N/m",
    default: 2e4,
    range: LawRange::POSITIVE,
    meaning: "normal stiffness of the toy law",
    source: "",
}];

/// The toy law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Toy {
    /// Normal stiffness [N/m].
    pub k: f64,
    /// Damping.
    pub damping: Damping,
}

impl ContactLaw for Toy {
    const NAME: &'static str = "toy";
    const KEYS: &'static [LawKey] = KEYS;

    fn normal<const REL: bool>(&self, overlap: f64, vn: f64, meff: f64, _: f64) -> NormalResponse {
        let d = &self.damping;
        let cn = Damping::coefficient::<REL>(d.cn, d.two_xi_n, meff, self.k);
        let f = self.k * overlap - cn * vn;
        NormalResponse {
            force: if f > 0.0 { f } else { 0.0 },
            kt: 0.0,
            ct: 0.0,
        }
    }

    fn elastic_energy(&self, overlap: f64, _reff: f64) -> f64 {
        let d = overlap.max(0.0);
        0.5 * self.k * d * d
    }

    fn relative_damping(&self) -> bool {
        self.damping.is_relative()
    }

    fn stiffness_for_dt(&self, _reff: f64) -> f64 {
        self.k
    }

    fn tangential_stiffness_for_dt(&self, _reff: f64) -> f64 {
        0.0
    }

    fn damping(&self) -> Damping {
        self.damping
    }

    fn damping_for_restitution(e: f64) -> Damping {
        Damping::from_restitution(e)
    }

    fn from_params(p: &LawParams) -> Self {
        Toy {
            k: p.value("k_toy"),
            damping: p.damping(Self::damping_for_restitution),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::contact::{LawParams, Model};
    use crate::{Friction, Grain, Integrator, Material, Rolling, Wall, World, WorldConfig};

    /// Registered by its one line: its name and key are listed, it builds from its key and a
    /// world runs it (a grain pressed into a wall feels k_toy d).
    #[test]
    fn the_toy_law_is_one_file_plus_one_registry_line() {
        assert!(Model::NAMES.contains(&"toy"));
        assert!(Model::all_keys().iter().any(|k| k.name == "k_toy"));
        let model = Model::from_name("toy", &LawParams::default().with("k_toy", 3e4)).unwrap();
        let friction = Friction {
            grain: 0.5,
            wall: 0.5,
            body: 0.5,
        };
        let mut w = World::new(WorldConfig {
            dt: 1e-5,
            gravity: [0.0, 0.0],
            material: Material::single(model, friction, Rolling::NONE),
            integrator: Integrator::SymplecticEuler,
            skin: None,
        });
        let (r, d) = (0.002, 1e-5);
        w.add_grain(Grain {
            pos: [0.0, r - d],
            vel: [0.0; 2],
            omega: 0.0,
            radius: r,
            mass: 1e-3,
        });
        w.add_wall(Wall::new([-0.01, 0.0], [0.01, 0.0]));
        w.compute_forces();
        let expected = 3e4 * d;
        assert!((w.grains.fy[0] - expected).abs() < 1e-9 * expected, "{}", w.grains.fy[0]);
    }
}
