//! The [`TestBed`](crate::testbed::TestBed)s: `stepped` (bed and custom worlds, one step at a
//! time), `wheel` (settle, then drive). The pendulum, projectile and column run their own
//! phases and are adapted in the scenario layer, next to their keys.

pub mod stepped;
pub mod wheel;
