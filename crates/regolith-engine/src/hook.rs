//! A way in for something outside the test bed that runs the world: a Python session that
//! pauses a run between its calls, reads the state and changes bodies and set points
//! (ARCHITECTURE.md "Driving a run from outside"). The world calls its hook before and after
//! each step; without one, a step pays one branch for each.

use crate::world::World;

/// Sees the world at both ends of every step and may change it.
pub trait StepHook: Send {
    /// Before the step's physics: the world is exactly as the previous step left it.
    /// An `Err` stops the run with that message.
    fn before_step(&mut self, _world: &mut World) -> Result<(), String> {
        Ok(())
    }
    /// Within the step, after the drives set the bodies' inputs and before the bodies move:
    /// an outside controller's torques and forces win over the drives' here.
    fn after_drives(&mut self, _bodies: &mut [crate::bodies::Body]) {}
    /// After the step. An `Err` stops the run with that message.
    fn after_step(&mut self, world: &mut World) -> Result<(), String>;
}

impl World {
    /// Installs (or with `None` removes) the hook called around every step. It is not part of
    /// a saved state.
    pub fn set_step_hook(&mut self, hook: Option<Box<dyn StepHook>>) {
        self.hook = hook;
    }

    /// Whether a step hook is installed.
    pub fn has_step_hook(&self) -> bool {
        self.hook.is_some()
    }

    /// Runs the hook's `before_step` (`before`) or `after_step`, if one is installed.
    pub(crate) fn call_hook(&mut self, before: bool) -> Result<(), crate::SimError> {
        let Some(mut hook) = self.hook.take() else {
            return Ok(());
        };
        let r = if before {
            hook.before_step(self)
        } else {
            hook.after_step(self)
        };
        // A hook that installed another keeps the new one.
        if self.hook.is_none() {
            self.hook = Some(hook);
        }
        r.map_err(|what| crate::SimError {
            step: self.steps,
            time: self.time,
            grain: None,
            what,
            dt: self.dt,
            stable_dt: self.dt,
            suggested_dt: self.dt,
            cause: Some("the run was stopped from outside".into()),
        })
    }
}
