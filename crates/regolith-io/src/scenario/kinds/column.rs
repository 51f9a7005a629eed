//! The `column` kind: granular column collapse (seed Appendix A), read from one key table
//! over [`ColumnParams`]. It runs whole (no checkpoints) and writes `profile.csv` besides.

use super::{Builtin, BuiltinText, KindSpec, TimeBase};
use crate::scenario::appendage::{table_keys, AppendageRun, Field, TableKind};
use crate::scenario::Scenario;
use regolith_engine::World;
use regolith_testbeds::column::{self, ColumnParams, ColumnRow, ProfileRow};
use regolith_testbeds::params::{ParamError, Progress, RunError};

pub(super) static KIND: KindSpec = KindSpec {
    name: "column",
    about: "granular column collapse (seed Appendix A)",
    keys: super::Keys::Table(table_keys::<ColumnParams>()),
    columns: || ColumnRow::COLUMNS.to_vec(),
    resumable: false,
    keeps_world: false,
    time: TimeBase::Drive("t since drive start (wall removal) [s]"),
    own_summary: true,
    builtins: &[Builtin {
        name: "column",
        about: "granular column collapse, a = 2, L0 = 0.15 m, radii 3.2-4.8 mm (seed Appendix A)",
        text: BuiltinText::Defaults(
            "# regolith built-in scenario `column`: granular column collapse of seed Appendix A.\n\
         # Grains settle in a box of width L0 and height a L0; the right wall is removed at\n\
         # column.remove_at. Outputs: timeseries.csv (front, height, kinetic energy),\n\
         # profile.csv (free surface h(x, t)), summary.json (runout_normalized,\n\
         # final_height_normalized, stop_time).\n",
        ),
    }],
    build: Scenario::table_bed,
};

impl TableKind for ColumnParams {
    const NAME: &'static str = "column";

    fn fields() -> Vec<Field<Self>> {
        vec![
            real!(
                "dt",
                "time step [s] (0.16 of the critical step of the lightest grain)",
                integrator.dt
            ),
            integrator!(integrator.kind),
            optional_real!(
                "settle_time",
                "settling before the wall goes [s] (default grows with the column height)",
                settle_time => |p: &ColumnParams| p.settle()
            ),
            optional_real!(
                "duration",
                "collapse, at most [s] (default 0.5 + 8 sqrt(a L0 / g)); stops at rest",
                duration => |p: &ColumnParams| p.collapse_duration()
            ),
            real!("thickness", "out-of-plane depth [m]", thickness),
            real!(
                "output.interval",
                "time between rows of timeseries.csv [s]",
                output_interval
            ),
            real!(
                "output.profile_interval",
                "time between profiles h(x, t) in profile.csv [s]",
                profile_interval
            ),
            real!("column.aspect", "a = H0 / L0", aspect),
            real!("column.width", "L0 [m]", width),
            optional_real!(
                "column.remove_at",
                "time the right wall is removed [s] (default settle_time + 0.1)",
                remove_at => |p: &ColumnParams| p.removal_time()
            ),
            real!(
                "column.rest_fraction",
                "at rest: kinetic energy below this fraction of its peak ...",
                rest_fraction
            ),
            real!("column.rest_hold", "... for this long [s]", rest_hold),
            real!(
                "bed.radius_min",
                "smallest grain radius [m] (Appendix A)",
                radius_min
            ),
            real!(
                "bed.radius_max",
                "largest grain radius [m] (Appendix A)",
                radius_max
            ),
            integer!("bed.seed", "random seed of the fill", seed),
            real!(
                "material.density",
                "glass-like grains [kg/m^3]",
                material.density
            ),
            model!(material.model),
            real!("material.kn", "normal stiffness [N/m]", material.kn),
            real!("material.kt", "tangential stiffness [N/m]", material.kt),
            real!(
                "material.young",
                "Young's modulus [Pa] (hertz_mindlin): as soft as kn, see the column module",
                material.young
            ),
            real!(
                "material.poisson",
                "Poisson's ratio (hertz_mindlin), in (-1, 0.5]",
                material.poisson
            ),
            real!(
                "material.restitution",
                "head-on restitution",
                material.restitution
            ),
            real!(
                "material.friction",
                "grain-grain friction",
                material.friction.grain
            ),
            real!(
                "material.rolling_friction",
                "rolling friction mu_r (0: none)",
                material.rolling_friction
            ),
            real!(
                "walls.friction",
                "grain-wall and floor friction",
                material.friction.wall
            ),
        ]
    }

    fn check(&self) -> Result<(), ParamError> {
        self.validate()
    }

    fn timing(&self) -> (f64, f64) {
        (self.integrator.dt, self.output_interval)
    }

    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        column::ColumnSummary::default().entries()
    }

    fn intervals(&self) -> Vec<(&'static str, f64, &'static str)> {
        vec![(
            "output.profile_interval",
            self.profile_interval,
            "a profile",
        )]
    }

    fn run(
        &self,
        prepare: &mut dyn FnMut(&mut World),
        on_sample: &mut dyn FnMut(&Progress),
    ) -> Result<AppendageRun, RunError> {
        let mut setup = column::column_world(self)?;
        prepare(&mut setup.world);
        let r = column::run_column(setup, on_sample)?;
        let profile = r.profile.iter().map(|r| r.to_vec()).collect();
        Ok(AppendageRun {
            rows: r.rows.iter().map(|r| r.to_vec()).collect(),
            summary: r.summary.entries(),
            tables: vec![("profile.csv", ProfileRow::COLUMNS.to_vec(), profile)],
        })
    }
}
