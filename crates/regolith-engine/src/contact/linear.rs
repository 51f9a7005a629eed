//! `linear`: the visco-elastic spring-dashpot law of the seed (Eq. 2.6-2.11), no tension:
//! F_n = max(0, K_n d_n + C_n d_n'), tangential spring K_t with damping C_t.

use super::{ContactLaw, Damping, LawKey, LawParams, LawRange, NormalResponse};

/// The keys of the linear law.
const KEYS: &[LawKey] = &[
    LawKey {
        name: "kn",
        unit: "N/m",
        default: 1e4,
        range: LawRange::POSITIVE,
        meaning: "normal stiffness K_n (linear law; also sets the rolling stiffness)",
        source: "Eq. 2.6",
    },
    LawKey {
        name: "kt",
        unit: "N/m",
        default: 500.0,
        range: LawRange::NON_NEGATIVE,
        meaning: "tangential stiffness K_t (linear law)",
        source: "Eq. 2.7",
    },
];

/// Linear spring-dashpot contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear {
    /// Normal stiffness K_n [N/m].
    pub kn: f64,
    /// Tangential stiffness K_t [N/m].
    pub kt: f64,
    /// Damping.
    pub damping: Damping,
}

impl ContactLaw for Linear {
    fn relative_damping(&self) -> bool {
        self.damping.is_relative()
    }

    const NAME: &'static str = "linear";
    const KEYS: &'static [LawKey] = KEYS;

    #[inline(always)]
    fn normal<const REL: bool>(
        &self,
        overlap: f64,
        vn: f64,
        meff: f64,
        _reff: f64,
    ) -> NormalResponse {
        let d = &self.damping;
        let cn = Damping::coefficient::<REL>(d.cn, d.two_xi_n, meff, self.kn);
        let ct = Damping::coefficient::<REL>(d.ct, d.two_xi_t, meff, self.kt);
        // d_n' = -vn: approaching grains (vn < 0) add damping force.
        let f = self.kn * overlap - cn * vn;
        NormalResponse {
            force: if f > 0.0 { f } else { 0.0 },
            kt: self.kt,
            ct,
        }
    }

    /// 1/2 K_n d^2, the integral of K_n d (Eq. 2.6 without the dashpot).
    fn elastic_energy(&self, overlap: f64, _reff: f64) -> f64 {
        let d = overlap.max(0.0);
        0.5 * self.kn * d * d
    }

    fn stiffness_for_dt(&self, _reff: f64) -> f64 {
        self.kn
    }

    fn tangential_stiffness_for_dt(&self, _reff: f64) -> f64 {
        self.kt
    }

    fn damping(&self) -> Damping {
        self.damping
    }

    /// Eq. 2.9-2.10: C = 2 xi sqrt(m_eff K) with xi inverted for the clamped oscillator
    /// ([`super::restitution`]).
    fn damping_for_restitution(e: f64) -> Damping {
        Damping::from_restitution(e)
    }

    fn from_params(p: &LawParams) -> Self {
        Linear {
            kn: p.value("kn"),
            kt: p.value("kt"),
            damping: p.damping(Self::damping_for_restitution),
        }
    }
}
