//! The `robot` kind: links joined by driven joints on a bed of the seed's soil (issue 32),
//! read from one key table over [`RobotParams`] plus its `[[links]]` and `[[joints]]`
//! arrays ([`spec`]).

mod builtins;
mod spec;

use super::shared;
use super::{Builtin, BuiltinText, KindSpec, TableKeys, TimeBase};
use crate::scenario::appendage::{self, table_keys, Field, Key, TableKind};
use crate::scenario::keyspec::{Range, DIMENSIONLESS, NO_UNIT};
use crate::scenario::{Scenario, ScenarioError, ScenarioErrors};
use regolith_engine::World;
use regolith_testbeds::params::{ParamError, RunError};
use regolith_testbeds::phased;
use regolith_testbeds::robot::controller::{ControllerKind, CONTROLLER_NAMES};
use regolith_testbeds::robot::metrics::{RobotRow, RobotSummary};
use regolith_testbeds::robot::run::RobotRunner;
use regolith_testbeds::robot::{build, RobotParams};
use regolith_testbeds::shapes::{Packing, PACKING_NAMES};
use toml::Value;

pub(super) static KIND: KindSpec = KindSpec {
    name: "robot",
    about: "links joined by driven joints (legs, wheels) walking on a bed of the seed's soil",
    keys: super::Keys::Table(TableKeys {
        parse,
        ..table_keys::<RobotParams>()
    }),
    columns: || RobotRow::COLUMNS.to_vec(),
    resumable: true,
    keeps_world: false,
    time: TimeBase::Drive("t since drive start [s]"),
    own_summary: true,
    builtins: &[
        Builtin {
            name: "hexapod",
            about: "a sagittal-plane RHex: two C-legs on the alternating-tripod clock at 1 Hz on 3,800 grains",
            text: BuiltinText::Toml(builtins::HEXAPOD),
        },
        Builtin {
            name: "wheel_leg",
            about: "the seed's lugged wheel driving a two-wheeled 2 kg rover at 2 rad/s",
            text: BuiltinText::Toml(builtins::WHEEL_LEG),
        },
        Builtin {
            name: "two_link_leg",
            about: "a hip and a knee swinging sinusoidally below a body on a vertical rail",
            text: BuiltinText::Toml(builtins::TWO_LINK_LEG),
        },
    ],
    build: Scenario::table_bed,
};

/// The key table's parse, with the errors of `links` and `joints` entries keyed by their
/// entry (`links[1].mass: ...` rather than `links: [1].mass: ...`).
fn parse(
    t: &toml::Table,
) -> Result<(appendage::Appendage, appendage::FrameOutput), ScenarioErrors> {
    (table_keys::<RobotParams>().parse)(t).map_err(|ScenarioErrors(errs)| {
        ScenarioErrors(
            errs.into_iter()
                .map(|e| match e.message.split_once(": ") {
                    Some((at, rest))
                        if (e.key == "links" || e.key == "joints") && at.starts_with('[') =>
                    {
                        ScenarioError::new(&format!("{}{at}", e.key), rest.to_string())
                    }
                    _ => e,
                })
                .collect(),
        )
    })
}

fn bed_packing() -> Field<RobotParams> {
    Field {
        key: "bed.packing",
        doc: "hcp | square | random (poured: settles during settle_time)",
        get: |p, _| Value::String(p.bed.packing.name().into()),
        set: |p, _, v| {
            p.bed.packing = v
                .as_str()
                .and_then(Packing::from_name)
                .ok_or_else(|| format!("= {v}: allowed one of {}", PACKING_NAMES.join(", ")))?;
            Ok(())
        },
        computed: false,
    }
}

fn robot_arrays() -> [Field<RobotParams>; 2] {
    [
        Field {
            key: "links",
            doc: "[[links]]: name, shape (polygon | svg | c_leg | rect | wheel), mass or density, position, angle",
            get: |p, _| spec::links_to(&p.robot.links),
            set: |p, _, v| {
                p.robot.links = spec::links_from(v)?;
                Ok(())
            },
            computed: false,
        },
        Field {
            key: "joints",
            doc: "[[joints]]: name, kind (revolute | prismatic | weld), parent, child, at, limits, motor",
            get: |p, _| spec::joints_to(&p.robot.joints),
            set: |p, _, v| {
                p.robot.joints = spec::joints_from(v)?;
                Ok(())
            },
            computed: false,
        },
    ]
}

impl TableKind for RobotParams {
    const NAME: &'static str = "robot";

    fn pairs_mut(&mut self) -> Option<&mut regolith_testbeds::pair_materials::PairOverrides> {
        Some(&mut self.pairs)
    }

    fn keys() -> Vec<Key<Self>> {
        let mut f: Vec<Key<Self>> = vec![
            real!("dt", "time step [s] (Table 3.2)", integrator.dt).like(&shared::spec("dt")),
            Key::from(integrator!(integrator.kind)).like(&shared::spec("integrator")),
            real!(
                "settle_time",
                "the bed and the standing robot settle [s]",
                settle_time
            ).unit("s").range(Range::NON_NEGATIVE),
            real!("duration", "drive phase [s]", duration).unit("s").range(Range::NON_NEGATIVE),
            real!(
                "thickness",
                "out-of-plane depth of grains and links [m]",
                thickness
            ).unit("m").range(Range::POSITIVE),
            real!(
                "output.interval",
                "time between rows of timeseries.csv and joints.csv [s]",
                output_interval
            ).like(&shared::spec("output.interval")),
            real!("bed.length", "box length [m]", bed.length).unit("m").range(Range::POSITIVE),
            real!("bed.depth", "filled depth [m]", bed.depth).unit("m").range(Range::POSITIVE),
            real!("bed.radius", "grain radius [m] (Table 3.2)", bed.radius).unit("m").range(Range::POSITIVE),
            Key::from(bed_packing()).keywords(|| PACKING_NAMES.to_vec()),
            integer!("bed.seed", "random seed of a poured bed", bed.seed).unit(DIMENSIONLESS).range(Range::NON_NEGATIVE),
            real!(
                "material.density",
                "grain density [kg/m^3] (Table 3.2)",
                material.density
            ).like(&shared::spec("material.density")),
            real!("material.kn", "normal stiffness [N/m]", material.kn).like(&shared::spec("material.kn")),
            real!("material.kt", "tangential stiffness [N/m]", material.kt).like(&shared::spec("material.kt")),
            real!("material.cn", "normal damping [N s/m]", material.cn).like(&shared::spec("material.cn")),
            real!("material.ct", "tangential damping [N s/m]", material.ct).like(&shared::spec("material.ct")),
            real!(
                "material.friction",
                "grain-grain friction mu_p",
                material.friction
            ).like(&shared::spec("material.friction")),
            real!(
                "walls.friction",
                "grain-wall friction mu_b",
                material.wall_friction
            ).like(&shared::spec("walls.friction")),
            real!("robot.friction", "grain-link friction mu_w", friction).unit(DIMENSIONLESS).range(Range::NON_NEGATIVE),
            real!(
                "robot.x",
                "where the robot frame's origin starts along the bed [m]",
                x
            ).unit("m").range(Range::FINITE),
            real!(
                "robot.clearance",
                "gap between the robot's lowest point and the bed's top at the start [m]",
                clearance
            ).unit("m").range(Range::NON_NEGATIVE),
            real!(
                "robot.density",
                "density of links that give neither density nor mass [kg/m^3]",
                density
            ).unit("kg/m^3").range(Range::POSITIVE),
            optional_real!(
                "robot.circle_radius",
                "largest circle lining a link that gives none [m] (default: bed.radius)",
                circle_radius => |p: &RobotParams| p.circle_radius.unwrap_or(p.bed.radius)
            ).unit("m").range(Range::POSITIVE),
            Key::from(keyword!(
                "controller.kind",
                "none (set points from Python) | constant | sinusoid | square | tripod (Buehler clock)",
                ControllerKind,
                controller.kind
            )).keywords(|| CONTROLLER_NAMES.to_vec()),
            real!(
                "controller.frequency",
                "gait cycles per second [Hz]",
                controller.frequency
            ).unit("Hz").range(Range::NON_NEGATIVE),
            real!(
                "controller.speed",
                "constant: joint speed [rad/s or m/s]",
                controller.speed
            ).unit("rad/s or m/s").range(Range::FINITE),
            real!(
                "controller.amplitude",
                "sinusoid, square: amplitude of the set point",
                controller.amplitude
            ).unit("rad, m, N m or N (by motor mode)").range(Range::FINITE),
            real!(
                "controller.offset",
                "sinusoid, square: offset of the set point",
                controller.offset
            ).unit("rad, m, N m or N (by motor mode)").range(Range::FINITE),
            real!(
                "controller.stance_angle",
                "tripod: angle swept in stance [rad]",
                controller.stance_angle
            ).unit("rad").range(Range::FINITE),
            real!(
                "controller.stance_fraction",
                "tripod: fraction of a cycle in stance",
                controller.stance_fraction
            ).unit(DIMENSIONLESS).range(Range::open(0.0, 1.0)),
            real!(
                "controller.phase",
                "lag of tripod (motor group) 1 behind group 0 [cycles]",
                controller.phase
            ).unit("cycles").range(Range::FINITE),
            real!(
                "controller.direction",
                "1 or -1 (clockwise: legs below their hips walk towards +x)",
                controller.direction
            ).unit(DIMENSIONLESS).range(Range::closed(-1.0, 1.0)),
        ];
        f.extend(robot_arrays().map(|a| Key::from(a).unit(NO_UNIT).range(Range::NotApplicable)));
        f
    }

    fn check(&self) -> Result<(), ParamError> {
        build::geometry(self).map(|_| ())
    }

    fn timing(&self) -> (f64, f64) {
        (self.integrator.dt, self.output_interval)
    }

    fn default_summary(&self) -> Vec<(&'static str, f64)> {
        RobotSummary::default().entries()
    }

    fn pieces(
        &self,
        prepare: &mut dyn FnMut(&mut World),
    ) -> Result<Option<Box<dyn phased::Runner>>, RunError> {
        let mut setup = build::robot_world(self)?;
        prepare(&mut setup.world);
        Ok(Some(Box::new(RobotRunner::new(setup))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regolith_testbeds::robot;

    fn parse_text(text: &str) -> Result<RobotParams, String> {
        let t: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
        let (a, _) = parse(&t).map_err(|e| e.to_string())?;
        Ok(a.params::<RobotParams>().unwrap().clone())
    }

    #[test]
    fn builtin_texts_state_the_builders() {
        let expand = crate::scenario::keywords::expand;
        assert_eq!(
            parse_text(&expand(builtins::HEXAPOD)).unwrap(),
            robot::hexapod()
        );
        assert_eq!(
            parse_text(&expand(builtins::WHEEL_LEG)).unwrap(),
            robot::wheel_leg()
        );
        assert_eq!(
            parse_text(&expand(builtins::TWO_LINK_LEG)).unwrap(),
            robot::two_link_leg()
        );
    }

    #[test]
    fn entry_errors_are_keyed_by_their_entry() {
        let text = builtins::HEXAPOD.replace("mass = 1.0", "mass = \"heavy\"");
        let e = parse_text(&text).unwrap_err();
        assert!(e.starts_with("links[0].mass: expected a number"), "{e}");
        let text = builtins::HEXAPOD.replace("shape = \"rect\"", "shape = \"blob\"");
        let e = parse_text(&text).unwrap_err();
        assert!(
            e.starts_with("links[0].shape = \"blob\" is not known"),
            "{e}"
        );
        let e = parse_text(&format!(
            "{}\n[controller]\nkind = \"walk\"\n",
            "scenario = \"robot\""
        ))
        .unwrap_err();
        assert!(e.contains("controller.kind") && e.contains("tripod"), "{e}");
    }
}
