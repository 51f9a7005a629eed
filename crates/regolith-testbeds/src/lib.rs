//! regolith-testbeds: the test beds of regolith (lugged wheel, pendulum, projectile, column;
//! the `bed` and `custom` worlds are built by the scenario layer from the same pieces), their
//! body geometry, controllers, filters and observers. Built on regolith-engine only: no file
//! formats and no printing. See ARCHITECTURE.md.
//!
//! # Parameters, checked before a world is built
//!
//! Each test bed's parameters are a plain struct with defaults; `validate` names the first
//! bad key, its value and what is allowed. The filters smooth the measured series the way the
//! thesis' experiments did: a Savitzky-Golay filter of order 2 keeps a parabola as it is.
//!
//! ```
//! use regolith_testbeds::filter::savitzky_golay;
//! use regolith_testbeds::pendulum::PendulumParams;
//!
//! // The experiment's pendulum: 40 x 13 disks of 14 mm.
//! let p = PendulumParams::experiment();
//! p.validate().expect("the experiment's pendulum is valid");
//! assert!(p.grain_count() > 0);
//!
//! // A bar wider than it is long is refused, naming the key.
//! let bad = PendulumParams { width: 2.0 * p.length, ..p };
//! assert_eq!(bad.validate().unwrap_err().key, "pendulum.width");
//!
//! let parabola: Vec<f64> = (0..20).map(|k| (k as f64).powi(2)).collect();
//! let smooth = savitzky_golay(&parabola, 5, 2).expect("a valid window");
//! assert!(parabola.iter().zip(&smooth).all(|(a, b)| (a - b).abs() < 1e-9));
//! ```
#![deny(missing_docs)]

pub mod beds;
pub mod column;
pub mod control;
pub mod filter;
pub mod material;
pub mod observe;
pub mod outline;
pub mod pair_materials;
pub mod params;
pub mod pendulum;
pub mod phased;
pub mod polygon;
pub mod projectile;
pub mod robot;
pub mod schema;
pub mod shapes;
pub mod testbed;
pub mod wheel;
