//! Contact parameters per material pair, in the manner of LAMMPS's per-type coefficients.
//!
//! Every contact has a pair type, fixed when the neighbour list is built (one byte per pair,
//! `PairList::kind`): grain-grain, grain-wall (analytic walls and wall-class body circles),
//! grain-body, and, when size classes are on, small-small (the grain-grain slot),
//! small-large and large-large. A [`PairMaterials`] gives each type its own law parameters and
//! friction; the force kernel reads them through [`PairCoefficients`] with one table index per
//! contact and no branch. Without one ([`crate::world::Material::pairs`] = `None`) the kernel
//! uses [`OneLaw`], the single law of the material, exactly as before per-pair tables existed.

use super::{ContactLaw, Friction, Model, Rolling};
use crate::grains::ElementClass;

/// Grain-grain, or small-small when size classes are on.
pub const GRAIN_GRAIN: u8 = 0;
/// Grain and an analytic wall or a wall-class body circle.
pub const GRAIN_WALL: u8 = 1;
/// Grain and a body circle.
pub const GRAIN_BODY: u8 = 2;
/// A small and a large grain (size classes on).
pub const SMALL_LARGE: u8 = 3;
/// Two large grains (size classes on).
pub const LARGE_LARGE: u8 = 4;
/// Number of pair types.
pub const PAIR_TYPES: usize = 5;
/// Scenario name of each pair type (`[material.pair.<name>]`), by index.
pub const PAIR_NAMES: [&str; PAIR_TYPES] = [
    "small-small",
    "grain_wall",
    "grain_body",
    "small-large",
    "large-large",
];

/// Slots of the per-type tables: a power of two, so that `kind & MASK` indexes them with no
/// bounds check.
const SLOTS: usize = 8;
const MASK: usize = SLOTS - 1;

/// How grains are split into a small and a large class.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SizeClasses {
    /// One class: every grain-grain contact is [`GRAIN_GRAIN`].
    Off,
    /// Grains of radius below this are small, the others large \[m\].
    At(f64),
    /// Split midway between the smallest and the largest free grain radius (a bidisperse
    /// bed's two sizes).
    Midway,
}

/// Law, friction and rolling resistance of each pair type. All laws are of the material's law
/// type (a table of one type is what the kernel is compiled for); their parameters differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairMaterials {
    /// Law of each pair type, by index ([`PAIR_NAMES`]).
    pub laws: [Model; PAIR_TYPES],
    /// Friction coefficient of each pair type.
    pub friction: [f64; PAIR_TYPES],
    /// Rolling resistance of each pair type.
    pub rolling: [Rolling; PAIR_TYPES],
    /// How grains are split into size classes.
    pub sizes: SizeClasses,
}

impl PairMaterials {
    /// Every pair type with the material's single law, its friction per class (grain-grain
    /// friction for the size-class pairs) and its rolling resistance: the table that changes
    /// nothing.
    pub fn uniform(law: Model, friction: Friction, rolling: Rolling) -> Self {
        PairMaterials {
            laws: [law; PAIR_TYPES],
            rolling: [rolling; PAIR_TYPES],
            friction: [
                friction.grain,
                friction.wall,
                friction.body,
                friction.grain,
                friction.grain,
            ],
            sizes: SizeClasses::Off,
        }
    }

    /// The radius that splits small from large grains, given the free grains' radii
    /// (infinite when size classes are off: every grain is small).
    pub fn split_radius(&self, radii: &[f64]) -> f64 {
        match self.sizes {
            SizeClasses::Off => f64::INFINITY,
            SizeClasses::At(r) => r,
            SizeClasses::Midway => {
                let lo = radii.iter().cloned().fold(f64::INFINITY, f64::min);
                let hi = radii.iter().cloned().fold(0.0, f64::max);
                if lo.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    f64::INFINITY
                }
            }
        }
    }

    /// Whether any pair type has rolling resistance.
    pub fn rolling_enabled(&self) -> bool {
        self.rolling.iter().any(Rolling::enabled)
    }

    /// Whether any law has a restitution-derived damping part.
    pub fn relative_damping(&self) -> bool {
        self.laws.iter().any(|l| l.damping().is_relative())
    }
}

/// Pair type of elements of classes `a`, `b` and radii `ra`, `rb`, with grains of radius below
/// `split` small ([`PairMaterials::split_radius`]).
#[inline]
pub fn pair_type(a: ElementClass, ra: f64, b: ElementClass, rb: f64, split: f64) -> u8 {
    match Friction::kind(a, b) {
        0 => match (ra >= split) as u8 + (rb >= split) as u8 {
            0 => GRAIN_GRAIN,
            1 => SMALL_LARGE,
            _ => LARGE_LARGE,
        },
        k => k,
    }
}

/// What the force kernel reads per contact: the law, friction and rolling resistance of its
/// pair type.
pub trait PairCoefficients<L: ContactLaw>: Sync {
    /// Law of pair type `kind`.
    fn law(&self, kind: u8) -> L;
    /// Friction coefficient of pair type `kind`.
    fn mu(&self, kind: u8) -> f64;
    /// Rolling resistance of pair type `kind`.
    fn rolling(&self, kind: u8) -> Rolling;
}

/// The material's single law and rolling resistance for every pair, friction by class (the
/// kernel compiles the law in as constants).
#[derive(Clone, Copy, Debug)]
pub struct OneLaw<L> {
    /// The law.
    pub law: L,
    /// Friction per class.
    pub friction: Friction,
    /// Rolling resistance of every pair.
    pub rolling: Rolling,
}

impl<L: ContactLaw> PairCoefficients<L> for OneLaw<L> {
    #[inline(always)]
    fn law(&self, _kind: u8) -> L {
        self.law
    }

    #[inline(always)]
    fn mu(&self, kind: u8) -> f64 {
        match kind {
            0 => self.friction.grain,
            1 => self.friction.wall,
            _ => self.friction.body,
        }
    }

    #[inline(always)]
    fn rolling(&self, _kind: u8) -> Rolling {
        self.rolling
    }
}

/// Law, friction and rolling resistance per pair type, as arrays indexed by the pair's type
/// byte.
#[derive(Clone, Copy, Debug)]
pub struct PairTable<L> {
    laws: [L; SLOTS],
    mu: [f64; SLOTS],
    rolling: [Rolling; SLOTS],
}

impl<L: ContactLaw> PairTable<L> {
    /// The table of `pairs`, whose laws are of type `L`; `default` fills the slots no type
    /// uses (and any law of another type, which [`PairMaterials`] never holds).
    pub fn new(default: L, pairs: &PairMaterials) -> Self {
        let mut laws = [default; SLOTS];
        let mut mu = [pairs.friction[GRAIN_BODY as usize]; SLOTS];
        for (slot, law) in laws.iter_mut().zip(&pairs.laws) {
            *slot = law.as_law::<L>().unwrap_or(default);
        }
        mu[..PAIR_TYPES].copy_from_slice(&pairs.friction);
        let mut rolling = [pairs.rolling[GRAIN_BODY as usize]; SLOTS];
        rolling[..PAIR_TYPES].copy_from_slice(&pairs.rolling);
        PairTable { laws, mu, rolling }
    }
}

impl<L: ContactLaw> PairCoefficients<L> for PairTable<L> {
    #[inline(always)]
    fn law(&self, kind: u8) -> L {
        self.laws[kind as usize & MASK]
    }

    #[inline(always)]
    fn mu(&self, kind: u8) -> f64 {
        self.mu[kind as usize & MASK]
    }

    #[inline(always)]
    fn rolling(&self, kind: u8) -> Rolling {
        self.rolling[kind as usize & MASK]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Damping, Linear};
    use ElementClass::*;

    fn linear(kn: f64) -> Model {
        Model::Linear(Linear {
            kn,
            kt: 0.5 * kn,
            damping: Damping::absolute(0.0, 0.0),
        })
    }

    #[test]
    fn pair_types_follow_classes_and_sizes() {
        let inf = f64::INFINITY;
        assert_eq!(pair_type(Grain, 1.0, Grain, 2.0, inf), GRAIN_GRAIN);
        assert_eq!(pair_type(Grain, 1.0, Wall, 2.0, 1.5), GRAIN_WALL);
        assert_eq!(pair_type(Body, 1.0, Grain, 2.0, 1.5), GRAIN_BODY);
        assert_eq!(pair_type(Grain, 1.0, Grain, 1.2, 1.5), GRAIN_GRAIN);
        assert_eq!(pair_type(Grain, 2.0, Grain, 1.0, 1.5), SMALL_LARGE);
        assert_eq!(pair_type(Grain, 2.0, Grain, 1.5, 1.5), LARGE_LARGE);
    }

    #[test]
    fn uniform_table_reads_as_the_single_law() {
        let f = Friction {
            grain: 0.1,
            wall: 0.2,
            body: 0.3,
        };
        let Model::Linear(l) = linear(1e4) else {
            unreachable!()
        };
        let rolling = Rolling::with_default_stiffness(0.1, 1e4);
        let one = OneLaw {
            law: l,
            friction: f,
            rolling,
        };
        let table = PairTable::new(l, &PairMaterials::uniform(linear(1e4), f, rolling));
        for kind in 0..3u8 {
            assert_eq!(table.law(kind), one.law(kind));
            assert_eq!(table.mu(kind), one.mu(kind));
            assert_eq!(table.rolling(kind), one.rolling(kind));
        }
    }

    #[test]
    fn each_pair_type_reads_its_own_entry() {
        let f = Friction {
            grain: 0.1,
            wall: 0.2,
            body: 0.3,
        };
        let mut pairs = PairMaterials::uniform(linear(1e4), f, Rolling::NONE);
        pairs.laws[SMALL_LARGE as usize] = linear(5e4);
        pairs.friction[LARGE_LARGE as usize] = 0.9;
        pairs.rolling[GRAIN_WALL as usize] = Rolling::with_default_stiffness(0.3, 1e4);
        let Model::Linear(l) = linear(1e4) else {
            unreachable!()
        };
        let table = PairTable::new(l, &pairs);
        assert_eq!(table.law(SMALL_LARGE).kn, 5e4);
        assert_eq!(table.law(GRAIN_GRAIN).kn, 1e4);
        assert_eq!(table.mu(LARGE_LARGE), 0.9);
        assert_eq!(table.mu(GRAIN_WALL), 0.2);
        assert_eq!(table.rolling(GRAIN_WALL).mu_r, 0.3);
        assert!(!table.rolling(GRAIN_GRAIN).enabled());
        assert!(pairs.rolling_enabled());
        assert_eq!(
            PairMaterials {
                sizes: SizeClasses::Midway,
                ..pairs
            }
            .split_radius(&[1.0, 3.0, 2.0]),
            2.0
        );
    }
}
