//! The experiment table reader (`experiment import`'s CSV logs with units in the header) and
//! the motor and track importers on what it reads; the `timeseries.csv` reader of calibration
//! targets.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regolith_io::experiment::gear::Gearbox;
use regolith_io::experiment::motor::{self, ImpactRule, MotorColumns, MotorOptions};
use regolith_io::experiment::series::Series;
use regolith_io::experiment::table::Log;
use regolith_io::experiment::track::{self, TrackOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = Series::parse("fuzz.csv", text);
    let Ok(log) = Log::parse("fuzz.csv", text) else {
        return;
    };
    let logs = [log];
    let o = MotorOptions {
        gear: Gearbox::new(128.0, 0.59).expect("the seed's gearbox"),
        torque_constant: Some(0.01),
        impact: ImpactRule::Detect {
            angle: 0.0,
            k: 5.0,
            baseline: None,
        },
        torque_name: "torque".into(),
        columns: MotorColumns {
            time: None,
            torque: None,
            current: None,
            speed: None,
            angle: None,
        },
    };
    let _ = motor::import(&logs, &o);
    let t = TrackOptions {
        time: None,
        x: Vec::new(),
        y: Vec::new(),
        px_per_m: Some(1000.0),
        window: 11,
        order: 3,
        omega: Some(2.0),
        radius: Some(0.1),
    };
    let _ = track::import(&logs, &t);
});
