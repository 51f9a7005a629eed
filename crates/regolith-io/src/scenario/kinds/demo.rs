//! A demo kind that exists only in tests, to show what a new kind costs: this module and one
//! line in the registry list ([`super::KINDS`]). `scenario = "drop"`: one grain falls freely
//! from `drop.height`; its time series is (t, y, vy).

use super::{Builtin, BuiltinText, KindSpec, TimeBase};
use crate::scenario::appendage::{table_keys, AppendageRun, Field, TableKind};
use crate::scenario::Scenario;
use regolith_engine::contact::{Friction, LawParams, Rolling};
use regolith_engine::grains::Grain;
use regolith_engine::world::{Material, World, WorldConfig};
use regolith_testbeds::params::{
    ContactModel, IntegratorKind, ParamError, Phase, Progress, RunError,
};

pub(super) static KIND: KindSpec = KindSpec {
    name: "drop",
    about: "one grain falling freely (a demo kind of the tests)",
    keys: super::Keys::Table(table_keys::<DropParams>()),
    columns: || vec!["t", "y", "vy"],
    resumable: false,
    keeps_world: false,
    time: TimeBase::Simulated,
    own_summary: true,
    builtins: &[Builtin {
        name: "drop",
        about: "a 1 mm grain falling 1 m",
        text: BuiltinText::Defaults("# regolith built-in scenario `drop`: a demo kind.\n"),
    }],
    build: Scenario::table_bed,
};

/// The demo's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct DropParams {
    dt: f64,
    duration: f64,
    output_interval: f64,
    height: f64,
    radius: f64,
    integrator: IntegratorKind,
}

impl Default for DropParams {
    fn default() -> Self {
        DropParams {
            dt: 1e-4,
            duration: 0.1,
            output_interval: 0.01,
            height: 1.0,
            radius: 1e-3,
            integrator: IntegratorKind::default(),
        }
    }
}

impl TableKind for DropParams {
    const NAME: &'static str = "drop";

    fn fields() -> Vec<Field<Self>> {
        vec![
            real!("dt", "time step [s]", dt),
            integrator!(),
            real!("duration", "fall time [s]", duration),
            real!("output.interval", "time between rows [s]", output_interval),
            real!("drop.height", "start height [m]", height),
            real!("drop.radius", "grain radius [m]", radius),
        ]
    }

    fn check(&self) -> Result<(), ParamError> {
        for (key, v) in [
            ("dt", self.dt),
            ("output.interval", self.output_interval),
            ("drop.radius", self.radius),
        ] {
            regolith_testbeds::params::positive(key, v)?;
        }
        Ok(())
    }

    fn timing(&self) -> (f64, f64) {
        (self.dt, self.output_interval)
    }

    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        vec![("final_speed", 0.0)]
    }

    fn run(
        &self,
        prepare: &mut dyn FnMut(&mut World),
        on_sample: &mut dyn FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        let law =
            ContactModel::default().law(&LawParams::default().with("kn", 1e4).with("kt", 500.0));
        let mut world = World::new(WorldConfig {
            dt: self.dt,
            gravity: [0.0, -9.81],
            material: Material {
                pairs: None,
                model: law,
                friction: Friction {
                    grain: 0.5,
                    wall: 0.5,
                    body: 0.5,
                },
                rolling: Rolling::NONE,
            },
            integrator: self.integrator.integrator(),
            skin: None,
        });
        world.add_grain(Grain {
            pos: [0.0, self.height],
            vel: [0.0; 2],
            omega: 0.0,
            radius: self.radius,
            mass: 1e-3,
        });
        prepare(&mut world);
        let total = (self.duration / self.dt).round() as u64;
        let every = ((self.output_interval / self.dt).round() as u64).max(1);
        let mut rows = Vec::new();
        for step in 1..=total {
            world.step()?;
            if step % every == 0 || step == total {
                let row = vec![world.time, world.grains.y[0], world.grains.vy[0]];
                on_sample(&Progress {
                    world: &world,
                    phase: Phase::Drive,
                    step,
                    total_steps: total,
                    row: Some(&row),
                });
                rows.push(row);
            }
        }
        let speed = -world.grains.vy[0];
        Ok(AppendageRun {
            rows,
            summary: vec![("final_speed", speed)],
            tables: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::run::FrameSpec;
    use crate::scenario::{builtin, Kind, Scenario};
    use regolith_engine::integrate::INTEGRATOR_NAMES;
    use regolith_testbeds::testbed::Sink;

    struct Quiet;
    impl Sink for Quiet {}

    fn err(text: &str, sets: &[&str]) -> String {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::from_toml(text, "t", &sets)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn a_new_kind_is_listed_printed_validated_swept_and_run() {
        // `scenario list` and `scenario print`: its built-in, every key with its comment and
        // the keyword lists of the registries.
        assert!(builtin::descriptions().iter().any(|(n, _)| *n == "drop"));
        let text = builtin::text("drop").unwrap();
        assert!(text.contains("[drop]\nheight = 1.0"), "{text}");
        assert!(text.contains("# start height [m]"), "{text}");
        assert!(text.contains(&INTEGRATOR_NAMES.join(" | ")), "{text}");
        // Validation: the closest key, a range, an unknown kind's list.
        let e = err("scenario = \"drop\"\n[drop]\nheigth = 2\n", &[]);
        assert!(
            e.contains("drop.heigth") && e.contains("`drop.height`"),
            "{e}"
        );
        let e = err("scenario = \"drop\"\n", &["drop.radius=-1"]);
        assert!(e.starts_with("drop.radius = -1"), "{e}");
        let e = err("scenario = \"dorp\"\n", &[]);
        assert!(e.contains("drop"), "{e}");
        // Sweeps know its keys; plots its time base.
        let paths = crate::sweep::scenario_key_paths();
        assert!(paths.iter().any(|p| p == "drop.height"), "{paths:?}");
        assert!(!Kind::from_name("drop").unwrap().driven());
        // The resolved text reproduces the scenario.
        let s = Scenario::builtin("drop", &["duration=0.2".into()]).unwrap();
        let again = Scenario::from_toml(&s.to_toml(), "resolved", &[]).unwrap();
        assert_eq!(again, s);
        // A short run through the run loop: free fall, as symplectic Euler integrates it
        // (v_n = g n dt exactly, y_n = h - g dt^2 n (n + 1) / 2).
        let dir = std::env::temp_dir().join(format!("regolith-demo-kind-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut bed = s.prepare().unwrap();
        // The summary's names are known before the run (calibrations check them).
        let keys = regolith_testbeds::testbed::TestBed::summary_keys(bed.as_ref());
        assert!(keys.iter().any(|k| k == "final_speed"), "{keys:?}");
        let frames = FrameSpec {
            every: None,
            formats: &[],
        };
        let out = crate::run::run(
            bed.as_mut(),
            &dir,
            frames,
            s.observers(),
            "d",
            1,
            &mut Quiet,
        )
        .unwrap();
        let series = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let mut lines = series.lines();
        assert_eq!(lines.next(), Some("t,y,vy"));
        let last: Vec<f64> = lines
            .last()
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        let (g, dt, n) = (9.81, 1e-4, 2000.0);
        assert!((last[0] - 0.2).abs() < 1e-12, "{last:?}");
        assert!(
            (last[1] - (1.0 - g * dt * dt * n * (n + 1.0) / 2.0)).abs() < 1e-9,
            "{last:?}"
        );
        let speed = out.summary["final_speed"].as_f64().unwrap();
        assert!((speed - g * dt * n).abs() < 1e-9, "{speed}");
        assert_eq!(out.summary["scenario"], "drop");
        for k in &keys {
            assert!(out.summary.get(k).is_some(), "{k} not in the summary");
        }
    }
}
