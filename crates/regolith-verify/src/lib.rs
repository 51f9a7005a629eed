//! regolith-verify: the verification cases behind `regolith validate` (analytic results,
//! conservation laws, published measurements) and the peer benchmark bed behind
//! `regolith bench`. See ARCHITECTURE.md.
#![warn(missing_docs)]

pub mod bench;
pub mod validate;
