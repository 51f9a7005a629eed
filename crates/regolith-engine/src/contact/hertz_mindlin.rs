//! `hertz_mindlin`: the non-linear Hertz normal law with Mindlin's tangential stiffness
//! (seed Eq. 2.14-2.19): F_n = 4/3 E* sqrt(R* d) d, K_n = 2 E* sqrt(R* d), K_t = 8 G* sqrt(R* d).
//! Damping uses the local stiffness: C = 2 xi sqrt(m_eff K(d)) when given by restitution.

use super::{ContactLaw, Damping, LawKey, LawParams, LawRange, NormalResponse};

/// The keys of the Hertz-Mindlin law.
const KEYS: &[LawKey] = &[
    LawKey {
        name: "young",
        unit: "Pa",
        default: 1e7,
        range: LawRange::POSITIVE,
        meaning: "Young's modulus (hertz_mindlin)",
        source: "Eq. 2.19",
    },
    LawKey {
        name: "poisson",
        unit: "dimensionless",
        default: 0.3,
        range: LawRange::above_to(-1.0, 0.5),
        meaning: "Poisson's ratio (hertz_mindlin)",
        source: "Eq. 2.19",
    },
];

/// Hertz-Mindlin contact between elements of one material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HertzMindlin {
    /// Effective Young's modulus E* \[Pa\] (Eq. 2.19).
    pub e_eff: f64,
    /// Effective shear modulus G* \[Pa\].
    pub g_eff: f64,
    /// Damping.
    pub damping: Damping,
}

impl HertzMindlin {
    /// Effective moduli for two bodies of one material with Young's modulus `young` \[Pa\] and
    /// Poisson ratio `poisson`: 1/E* = 2 (1 - nu^2)/E, 1/G* = 2 (2 - nu)/G, G = E/(2(1 + nu)).
    pub fn from_material(young: f64, poisson: f64, damping: Damping) -> Self {
        let g = young / (2.0 * (1.0 + poisson));
        HertzMindlin {
            e_eff: young / (2.0 * (1.0 - poisson * poisson)),
            g_eff: g / (2.0 * (2.0 - poisson)),
            damping,
        }
    }
}

impl ContactLaw for HertzMindlin {
    fn relative_damping(&self) -> bool {
        self.damping.is_relative()
    }

    const NAME: &'static str = "hertz_mindlin";
    const KEYS: &'static [LawKey] = KEYS;

    #[inline(always)]
    fn normal<const REL: bool>(
        &self,
        overlap: f64,
        vn: f64,
        meff: f64,
        reff: f64,
    ) -> NormalResponse {
        let d = if overlap > 0.0 { overlap } else { 0.0 };
        let a = (reff * d).sqrt();
        let kn = 2.0 * self.e_eff * a;
        let kt = 8.0 * self.g_eff * a;
        let dmp = &self.damping;
        let cn = Damping::coefficient::<REL>(dmp.cn, dmp.two_xi_n, meff, kn);
        let ct = Damping::coefficient::<REL>(dmp.ct, dmp.two_xi_t, meff, kt);
        let f = (4.0 / 3.0) * self.e_eff * a * d - cn * vn;
        NormalResponse {
            force: if f > 0.0 && overlap > 0.0 { f } else { 0.0 },
            kt,
            ct,
        }
    }

    /// 8/15 E* sqrt(R*) d^(5/2), the integral of the Hertz force 4/3 E* sqrt(R* d) d
    /// (Eq. 2.14 without the dashpot).
    fn elastic_energy(&self, overlap: f64, reff: f64) -> f64 {
        let d = overlap.max(0.0);
        (8.0 / 15.0) * self.e_eff * (reff * d).sqrt() * d * d
    }

    /// Local stiffness at an overlap of 1% of the effective radius, a generous bound for beds.
    fn stiffness_for_dt(&self, reff: f64) -> f64 {
        2.0 * self.e_eff * (reff * 0.01 * reff).sqrt()
    }

    /// Mindlin's 8 G* a at the same overlap (contact radius a = sqrt(reff overlap)).
    fn tangential_stiffness_for_dt(&self, reff: f64) -> f64 {
        8.0 * self.g_eff * (reff * 0.01 * reff).sqrt()
    }

    fn damping(&self) -> Damping {
        self.damping
    }

    /// Tsuji-type damping on the local stiffness, C = 2 xi sqrt(m_eff K_n(d)), with the
    /// damping ratio of the clamped oscillator for `e` (a rebound near `e` over the usual
    /// impact speeds; the test beds' checks measure it).
    fn damping_for_restitution(e: f64) -> Damping {
        Damping::from_restitution(e)
    }

    fn from_params(p: &LawParams) -> Self {
        HertzMindlin::from_material(
            p.value("young"),
            p.value("poisson"),
            p.damping(Self::damping_for_restitution),
        )
    }
}
