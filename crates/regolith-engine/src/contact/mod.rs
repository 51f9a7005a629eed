//! Contact laws (force stage of the step). One law per file, named as its scenario keyword
//! (`linear`, `hertz_mindlin`); all of them share the tangential spring with Coulomb cap and the
//! optional rolling resistance implemented here, and serve grain-grain, grain-wall and grain-body
//! contacts alike.
//!
//! Sign conventions (seed Eq. 2.4-2.8): `n_hat` points from j to i, the overlap is
//! `r_i + r_j - |x_i - x_j|`, `t_hat = (-n_y, n_x)`. The force returned acts on i; j gets its
//! opposite.

pub mod keys;
pub mod pairs;
pub mod restitution;
pub mod rolling;
pub mod stability;

pub use keys::{LawKey, LawParams, LawRange};
pub use pairs::{PairMaterials, SizeClasses};
pub use rolling::Rolling;

/// A contact law in parts: its normal part (force and the stiffness/damping the tangential
/// spring uses at this overlap), its own restitution-to-damping mapping and its parameter
/// keys. The tangential spring with Coulomb cap ([`contact_force`]) and the rolling
/// resistance ([`rolling`]) are shared by every law; the parameters per material pair are
/// [`pairs`]. A law states only what it needs; the shared code does the rest.
pub trait ContactLaw: Sync + Send + Copy + 'static {
    /// Scenario keyword of the law.
    const NAME: &'static str;
    /// Its parameters as `material` keys (`kn`, `kt`): the scenario key tables, their range
    /// checks and the key reference read these ([`keys`]).
    const KEYS: &'static [LawKey];
    /// Normal force magnitude and tangential coefficients.
    ///
    /// `overlap` \[m\] (>= 0 inside a contact), `vn` = (v_i - v_j) . n_hat [m/s] (positive when
    /// separating), `meff` effective mass \[kg\], `reff` effective radius \[m\].
    ///
    /// `REL` says whether the damping has a restitution-derived part (`two_xi != 0`); without
    /// it the effective mass is never needed and the kernel skips computing it.
    fn normal<const REL: bool>(
        &self,
        overlap: f64,
        vn: f64,
        meff: f64,
        reff: f64,
    ) -> NormalResponse;
    /// Energy stored by the elastic part of the normal force at `overlap` \[J\]: the integral
    /// of F_n(d) with no damping from 0 to `overlap` (0 when not touching). Used only by the
    /// energy budget ([`crate::energy`]).
    fn elastic_energy(&self, overlap: f64, reff: f64) -> f64;
    /// Whether the damping has a part scaled by sqrt(m_eff K).
    fn relative_damping(&self) -> bool;
    /// Normal stiffness used for the critical time step at a typical overlap [N/m].
    fn stiffness_for_dt(&self, reff: f64) -> f64;
    /// Tangential stiffness at the same overlap [N/m].
    fn tangential_stiffness_for_dt(&self, reff: f64) -> f64;
    /// The law's damping.
    fn damping(&self) -> Damping;
    /// The damping that makes a head-on collision rebound with restitution `e` under this
    /// law (each normal law has its own mapping; [`LawParams::damping`] calls it).
    fn damping_for_restitution(e: f64) -> Damping;
    /// The law built from the scenario's parameters (its [`ContactLaw::KEYS`], each present).
    fn from_params(p: &LawParams) -> Self;
}

/// What a law's normal part returns.
#[derive(Clone, Copy, Debug)]
pub struct NormalResponse {
    /// Normal force magnitude, >= 0 \[N\].
    pub force: f64,
    /// Tangential spring stiffness at this overlap [N/m].
    pub kt: f64,
    /// Tangential damping coefficient [N s/m].
    pub ct: f64,
}

/// Damping coefficients of a law: an absolute part (Table 3.2 gives C_n, C_t directly) plus a
/// part scaled by `sqrt(m_eff K)` (from a restitution coefficient, Eq. 2.9-2.10). Exactly one
/// of the two is non-zero in practice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// Absolute normal damping C_n [N s/m].
    pub cn: f64,
    /// Absolute tangential damping C_t [N s/m].
    pub ct: f64,
    /// 2 xi for the normal direction (dimensionless).
    pub two_xi_n: f64,
    /// 2 xi for the tangential direction (dimensionless).
    pub two_xi_t: f64,
}

impl Damping {
    /// Damping given directly [N s/m].
    pub fn absolute(cn: f64, ct: f64) -> Self {
        Damping {
            cn,
            ct,
            two_xi_n: 0.0,
            two_xi_t: 0.0,
        }
    }

    /// Damping that makes a head-on collision rebound with restitution `e` under the law as
    /// implemented (see [`restitution`]).
    pub fn from_restitution(e: f64) -> Self {
        let xi = restitution::damping_ratio_for_restitution(e);
        Damping {
            cn: 0.0,
            ct: 0.0,
            two_xi_n: 2.0 * xi,
            two_xi_t: 2.0 * xi,
        }
    }

    #[inline(always)]
    pub(crate) fn coefficient<const REL: bool>(abs: f64, two_xi: f64, meff: f64, k: f64) -> f64 {
        if REL {
            abs + two_xi * (meff * k).sqrt()
        } else {
            abs
        }
    }

    /// Whether a part scales with sqrt(m_eff K).
    pub fn is_relative(&self) -> bool {
        self.two_xi_n != 0.0 || self.two_xi_t != 0.0
    }
}

/// Friction coefficients per pair of element classes (seed Table 3.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// Grain-grain mu_p.
    pub grain: f64,
    /// Grain-wall mu_b.
    pub wall: f64,
    /// Grain-body mu_w.
    pub body: f64,
}

impl Friction {
    /// Coefficient for a pair of classes (the non-grain side decides).
    pub fn between(&self, a: crate::grains::ElementClass, b: crate::grains::ElementClass) -> f64 {
        match Self::kind(a, b) {
            0 => self.grain,
            1 => self.wall,
            _ => self.body,
        }
    }

    /// Friction class of a pair: 0 grain-grain, 1 grain-wall, 2 grain-body.
    pub fn kind(a: crate::grains::ElementClass, b: crate::grains::ElementClass) -> u8 {
        use crate::grains::ElementClass::*;
        match (a, b) {
            (Wall, _) | (_, Wall) => 1,
            (Body, _) | (_, Body) => 2,
            _ => 0,
        }
    }
}

/// Kinematics of one contact as the force kernel sees it.
#[derive(Clone, Copy, Debug)]
pub struct ContactKinematics {
    /// Unit normal from j to i.
    pub n_hat: [f64; 2],
    /// Overlap \[m\].
    pub overlap: f64,
    /// Relative velocity v_i - v_j [m/s].
    pub dv: [f64; 2],
    /// omega_i r_i + omega_j r_j [m/s]: the spin part of the contact-point sliding velocity.
    pub spin: f64,
    /// omega_i - omega_j [rad/s]: relative rolling rate.
    pub roll_rate: f64,
    /// Effective mass \[kg\].
    pub meff: f64,
    /// Effective radius \[m\].
    pub reff: f64,
    /// Radius of i and j \[m\] (lever arms of the tangential force).
    pub r_i: f64,
    /// Radius of j \[m\].
    pub r_j: f64,
    /// Friction coefficient of this pair.
    pub mu: f64,
}

/// Result of one contact on i.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Force on i (j gets the opposite) \[N\].
    pub force: [f64; 2],
    /// Tangential force times the lever fraction |x_i - x_j| / (r_i + r_j) \[N\]: the torque on
    /// each side is `-r * lever` (same sign on i and j), plus the rolling moment.
    pub lever: f64,
    /// Rolling moment on i (j gets the opposite) [N m].
    pub roll: f64,
    /// Normal force magnitude \[N\].
    pub normal: f64,
}

impl ContactForce {
    /// Torque on i, of radius `r_i` [N m].
    pub fn torque_i(&self, r_i: f64) -> f64 {
        -r_i * self.lever + self.roll
    }

    /// Torque on j, of radius `r_j` [N m].
    pub fn torque_j(&self, r_j: f64) -> f64 {
        -r_j * self.lever - self.roll
    }
}

/// Force of one contact, updating its tangential spring `spring_t` (a scalar along the current
/// tangent: in 2D the spring rotates with the contact, so it needs no re-projection) and its
/// rolling angle `spring_r`. Branch-free (selects only) so that the pair loop vectorises.
#[inline(always)]
pub fn contact_force<L: ContactLaw, const ROLL: bool, const REL: bool>(
    law: &L,
    rolling: &Rolling,
    k: &ContactKinematics,
    dt: f64,
    spring_t: &mut f64,
    spring_r: &mut f64,
) -> ContactForce {
    let [nx, ny] = k.n_hat;
    let vn = k.dv[0] * nx + k.dv[1] * ny;
    // Lever arms to the contact point: l = r |x_i - x_j| / (r_i + r_j), so l_i + l_j equals the
    // centre distance (a wall has r_j = 0: l_i is the distance to the wall). The tangential
    // force then has no net moment and angular momentum is conserved exactly.
    let arm = 1.0 - k.overlap / (k.r_i + k.r_j);
    // Sliding velocity of the contact point of i relative to j, along t_hat = (-ny, nx).
    let vt = -k.dv[0] * ny + k.dv[1] * nx - k.spin * arm;
    let nr = law.normal::<REL>(k.overlap, vn, k.meff, k.reff);
    let fn_ = nr.force;

    // Tangential spring (Eq. 2.7-2.8) with Coulomb cap; at the cap the spring is reset to the
    // value that gives exactly the capped force (the sliding value).
    let xi = *spring_t + vt * dt;
    let trial = -(nr.kt * xi + nr.ct * vt);
    let cap = k.mu * fn_;
    let sliding = trial.abs() > cap;
    let capped = if trial >= 0.0 { cap } else { -cap };
    let ft = if sliding { capped } else { trial };
    let inv_kt = if nr.kt > 0.0 { 1.0 / nr.kt } else { 0.0 };
    let xi_new = if sliding {
        -(ft + nr.ct * vt) * inv_kt
    } else {
        xi
    };
    *spring_t = xi_new;

    let mut torque_roll = 0.0;
    if ROLL {
        torque_roll = rolling.moment(k.roll_rate, k.reff, fn_, dt, spring_r);
    }
    ContactForce {
        force: [fn_ * nx - ft * ny, fn_ * ny + ft * nx],
        lever: arm * ft,
        roll: torque_roll,
        normal: fn_,
    }
}

/// Code run with the world's law as a type, so that the kernel is compiled once per law.
pub trait LawVisitor {
    /// What the visit gives.
    type Output;
    /// Runs with `law`.
    fn visit<L: ContactLaw>(self, law: L) -> Self::Output;
}

/// Makes [`Model`] from the list of laws: the variants, their keywords and keys, lookup by
/// keyword and the dispatch (ARCHITECTURE.md "Adding a contact law": the law's file plus one
/// line here).
macro_rules! contact_laws {
    ($($(#[$attr:meta])* $variant:ident => $module:ident :: $law:ident,)*) => {
        $($(#[$attr])* pub mod $module;)*
        $($(#[$attr])* pub use $module::$law;)*

        /// The contact law of a world.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Model {
            $(
                #[doc = concat!("`", stringify!($law), "`.")]
                $(#[$attr])*
                $variant($law),
            )*
        }

        impl Model {
            /// Scenario keyword of each law.
            pub const NAMES: &'static [&'static str] = &[$($(#[$attr])* <$law>::NAME,)*];

            /// The law a scenario gets when it names none: the first registered.
            pub const DEFAULT: &'static str = Self::NAMES[0];

            /// The `material` keys each law of [`Model::NAMES`] reads, in the same order.
            pub const KEYS: &'static [&'static [LawKey]] = &[$($(#[$attr])* <$law>::KEYS,)*];

            /// The law named `name`, built from `params` (a key it does not hold takes the
            /// key's default).
            pub fn from_name(name: &str, params: &LawParams) -> Option<Model> {
                $($(#[$attr])* if name == <$law>::NAME {
                    let p = params.with_defaults(<$law>::KEYS);
                    return Some(Model::$variant(<$law>::from_params(&p)));
                })*
                None
            }

            /// The law as type `L`, when it is one (per-pair tables hold one law type).
            pub fn as_law<L: ContactLaw>(&self) -> Option<L> {
                match self {
                    $($(#[$attr])* Model::$variant(l) => (l as &dyn std::any::Any).downcast_ref::<L>().copied(),)*
                }
            }

            /// Runs `v` with the law as a type.
            pub fn visit<V: LawVisitor>(self, v: V) -> V::Output {
                match self {
                    $($(#[$attr])* Model::$variant(l) => v.visit(l),)*
                }
            }
        }
    };
}

contact_laws! {
    Linear => linear::Linear,
    HertzMindlin => hertz_mindlin::HertzMindlin,
    #[cfg(any(test, feature = "toy-law"))]
    Toy => toy::Toy,
}

/// Reads one property of the law.
struct Read<F>(F);

impl<R, F: Fn(&dyn LawProperties) -> R> LawVisitor for Read<F> {
    type Output = R;
    fn visit<L: ContactLaw>(self, law: L) -> R {
        (self.0)(&law)
    }
}

/// The object-safe part of [`ContactLaw`], for reading a law's properties.
trait LawProperties {
    fn name(&self) -> &'static str;
    fn stiffness_for_dt(&self, reff: f64) -> f64;
    fn tangential_stiffness_for_dt(&self, reff: f64) -> f64;
    fn damping(&self) -> Damping;
}

impl<L: ContactLaw> LawProperties for L {
    fn name(&self) -> &'static str {
        L::NAME
    }
    fn stiffness_for_dt(&self, reff: f64) -> f64 {
        ContactLaw::stiffness_for_dt(self, reff)
    }
    fn tangential_stiffness_for_dt(&self, reff: f64) -> f64 {
        ContactLaw::tangential_stiffness_for_dt(self, reff)
    }
    fn damping(&self) -> Damping {
        ContactLaw::damping(self)
    }
}

impl Model {
    /// Scenario keyword.
    pub fn name(&self) -> &'static str {
        self.visit(Read(|l: &dyn LawProperties| l.name()))
    }

    /// The law's damping.
    pub fn damping(&self) -> Damping {
        self.visit(Read(|l: &dyn LawProperties| l.damping()))
    }

    /// The keys of the law named `name` (`None`: no such law).
    pub fn keys_of(name: &str) -> Option<&'static [LawKey]> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|k| Self::KEYS[k])
    }

    /// Every law's keys once each, in registry order (a key two laws share is listed once).
    pub fn all_keys() -> Vec<&'static LawKey> {
        let mut out: Vec<&'static LawKey> = Vec::new();
        for key in Self::KEYS.iter().flat_map(|k| k.iter()) {
            if !out.iter().any(|k| k.name == key.name) {
                out.push(key);
            }
        }
        out
    }

    /// Stiffness used in the critical time step for a contact of effective radius `reff`.
    pub fn stiffness_for_dt(&self, reff: f64) -> f64 {
        self.visit(Read(|l: &dyn LawProperties| l.stiffness_for_dt(reff)))
    }

    /// Stable time step of an element of mass `mass` \[kg\] and radius `radius` \[m\] in a dense
    /// packing ([`stability::packing_stable_dt`]), at the stiffness of a typical overlap and
    /// with the damping of a contact of effective mass `mass` (the largest it can have) \[s\].
    pub fn stable_dt(&self, mass: f64, radius: f64) -> f64 {
        let (kn, kt, d) = self.visit(Read(|l: &dyn LawProperties| {
            (
                l.stiffness_for_dt(0.5 * radius),
                l.tangential_stiffness_for_dt(0.5 * radius),
                l.damping(),
            )
        }));
        let cn = Damping::coefficient::<true>(d.cn, d.two_xi_n, mass, kn);
        let ct = Damping::coefficient::<true>(d.ct, d.two_xi_t, mass, kt);
        stability::packing_stable_dt(mass, kn, kt, cn, ct)
    }
}
