//! The `column` kind: granular column collapse (seed Appendix A), read from one key table
//! over [`ColumnParams`]. It runs whole (no checkpoints) and writes `profile.csv` besides.

use super::shared;
use super::{Builtin, BuiltinText, KindSpec, TimeBase};
use crate::scenario::appendage::{table_keys, AppendageRun, Key, TableKind};
use crate::scenario::keyspec::{Range, DIMENSIONLESS};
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
    fn pairs_mut(&mut self) -> Option<&mut regolith_testbeds::pair_materials::PairOverrides> {
        Some(&mut self.material.pairs)
    }

    fn keys() -> Vec<Key<Self>> {
        let mut keys = shared::time_step("0.16 of the critical step of the lightest grain");
        keys.extend([
            optional_real!(
                "settle_time",
                "settling before the wall goes (default grows with the column height)",
                settle_time => |p: &ColumnParams| p.settle()
            )
            .unit("s")
            .range(Range::NON_NEGATIVE),
            optional_real!(
                "duration",
                "collapse, at most (default 0.5 + 8 sqrt(a L0 / g)); stops at rest",
                duration => |p: &ColumnParams| p.collapse_duration()
            )
            .unit("s")
            .range(Range::POSITIVE),
            real!("thickness", "out-of-plane depth", thickness)
                .unit("m")
                .range(Range::POSITIVE),
            real!(
                "output.interval",
                "time between rows of timeseries.csv",
                output_interval
            )
            .like(&shared::spec("output.interval")),
            real!(
                "output.profile_interval",
                "time between profiles h(x, t) in profile.csv",
                profile_interval
            )
            .unit("s")
            .range(Range::POSITIVE),
            real!("column.aspect", "a = H0 / L0", aspect)
                .unit(DIMENSIONLESS)
                .range(Range::POSITIVE)
                .source("seed Appendix A"),
            real!("column.width", "L0", width)
                .unit("m")
                .range(Range::POSITIVE)
                .source("seed Appendix A"),
            optional_real!(
                "column.remove_at",
                "time the right wall is removed (default settle_time + 0.1)",
                remove_at => |p: &ColumnParams| p.removal_time()
            )
            .unit("s")
            .range(Range::NON_NEGATIVE),
            real!(
                "column.rest_fraction",
                "at rest: kinetic energy below this fraction of its peak ...",
                rest_fraction
            )
            .unit(DIMENSIONLESS)
            .range(Range::open(0.0, 1.0)),
            real!("column.rest_hold", "... for this long", rest_hold)
                .unit("s")
                .range(Range::NON_NEGATIVE),
            real!("bed.radius_min", "smallest grain radius", radius_min)
                .unit("m")
                .range(Range::POSITIVE)
                .source("seed Appendix A"),
            real!("bed.radius_max", "largest grain radius", radius_max)
                .unit("m")
                .range(Range::POSITIVE)
                .source("seed Appendix A"),
            integer!("bed.seed", "random seed of the fill", seed)
                .unit(DIMENSIONLESS)
                .range(Range::NON_NEGATIVE),
        ]);
        keys.extend(shared::material(
            &["material.rolling_friction"],
            &[
                ("material.density", "glass-like grains"),
                ("material.young", "as soft as kn, see the column module"),
                ("walls.friction", "grain-wall and floor friction"),
            ],
        ));
        keys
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

shared_params!(ColumnParams);
