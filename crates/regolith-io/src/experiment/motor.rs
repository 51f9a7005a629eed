//! Motor logs (seed sections 4.2-4.3): time plus motor torque, or current with a torque
//! constant, optional motor speed and encoder angle. The torque on the appendage is Eq. 4.1
//! with tau_0 the mean motor torque before the impact; repeated runs are aligned at their
//! impacts and averaged (Fig. 4.14).

use super::average::{average, Run};
use super::gear::Gearbox;
use super::impact::{from_angle, from_threshold};
use super::series::Series;
use super::table::{Column, Log};
use super::units::Quantity;
use super::Result;
use serde_json::{json, Value};

/// Columns named by flags (`None`: found by their usual names).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MotorColumns {
    /// Time.
    pub time: Option<String>,
    /// Motor torque.
    pub torque: Option<String>,
    /// Motor current.
    pub current: Option<String>,
    /// Motor speed.
    pub speed: Option<String>,
    /// Encoder angle.
    pub angle: Option<String>,
}

/// How impacts are found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ImpactRule {
    /// From the encoder, where it has a column (angle reaching this value \[rad\]), else from
    /// the torque above baseline + k sigma, the baseline being the first `baseline` seconds
    /// (`None`: the first 10 % of the log).
    Detect {
        /// Angle of impact \[rad\] on the output shaft.
        angle: f64,
        /// k of the torque criterion.
        k: f64,
        /// Length of the baseline \[s\].
        baseline: Option<f64>,
    },
    /// No impact: tau_0 = 0 and runs aligned at their first samples.
    None,
}

/// Options of a motor import.
#[derive(Clone, Debug, PartialEq)]
pub struct MotorOptions {
    /// The gearbox.
    pub gear: Gearbox,
    /// Motor torque constant [N m/A], for current logs.
    pub torque_constant: Option<f64>,
    /// Impact rule.
    pub impact: ImpactRule,
    /// The DEM column the appendage torque goes to (`torque`, `torque_input`).
    pub torque_name: String,
    /// Columns named by flags.
    pub columns: MotorColumns,
}

const TORQUE: [&str; 4] = ["torque", "motor_torque", "tau", "motor_tau"];
const CURRENT: [&str; 3] = ["current", "motor_current", "i"];
const SPEED: [&str; 4] = ["speed", "motor_speed", "omega", "rpm"];
const ANGLE: [&str; 5] = ["angle", "encoder", "encoder_angle", "position", "theta"];

/// A flag's column, or an error naming the flag and the columns there are.
fn flagged(log: &Log, flag: &Option<String>, key: &str, names: &[&str]) -> Result<Option<usize>> {
    match (flag, log.find(flag.as_deref(), names)) {
        (Some(f), None) => Err(format!(
            "{}: {key} `{f}` is not a column (columns: {})",
            log.file,
            log.headers.join(", ")
        )),
        (_, k) => Ok(k),
    }
}

/// Imports one or more logs of repeated runs; returns the series and the `source.json` value.
pub fn import(logs: &[Log], o: &MotorOptions) -> Result<(Series, Value)> {
    if let Some(k) = o.torque_constant {
        if !(k.is_finite() && k > 0.0) {
            return Err(format!("--torque-constant = {k}: allowed > 0 [N m/A]"));
        }
    }
    let mut runs = Vec::new();
    let mut files = Vec::new();
    for log in logs {
        let (run, file) = one_run(log, o)?;
        runs.push(run);
        files.push(file);
    }
    let ncol = runs.iter().map(|r| r.columns.len()).min().unwrap_or(1);
    for r in &mut runs {
        r.columns.truncate(ncol);
    }
    let avg = average(&runs)?;
    if let Some(k) = avg
        .mean
        .iter()
        .chain(&avg.std)
        .position(|c| c.iter().any(|v| v.is_infinite()))
    {
        return Err(format!(
            "the {} of the logs overflows (values near 1e308): expected torques and speeds in \
             the units their headers name",
            if k < avg.mean.len() {
                "mean"
            } else {
                "standard deviation"
            }
        ));
    }
    for (f, s) in files.iter_mut().zip(&avg.shifts) {
        f["shift_s"] = json!(s);
    }
    let mut series = Series::default();
    series.push("t", avg.t.clone());
    let mut names = vec![o.torque_name.clone()];
    if ncol > 1 {
        names.push("omega".into());
    }
    for (k, name) in names.iter().enumerate() {
        series.push(name, avg.mean[k].clone());
        series.push(&format!("{name}_std"), avg.std[k].clone());
    }
    let torque = &avg.mean[0];
    let (kp, peak) =
        torque.iter().enumerate().fold(
            (0, f64::NEG_INFINITY),
            |a, (k, &v)| if v > a.1 { (k, v) } else { a },
        );
    let source = json!({
        "kind": "motor",
        "runs": logs.len(),
        "files": files,
        "constants": {
            "gear_ratio": o.gear.ratio,
            "r_gear": 1.0 / o.gear.ratio,
            "efficiency": o.gear.efficiency,
            "torque_constant": o.torque_constant,
        },
        "equation": "Eq. 4.1: tau_p = eta (tau - tau_0) / r_gear, r_gear = 1 / gear_ratio, \
                     tau_0 the mean motor torque before the impact; omega = motor speed / \
                     gear_ratio",
        "impact_time": runs[0].impact,
        "peak": {"column": o.torque_name, "value": peak, "time": avg.t[kp]},
        "units": {"t": "s", o.torque_name.clone(): "N m", "omega": "rad/s"},
    });
    Ok((series, source))
}

/// One log as a run on the output shaft (Eq. 4.1), with its entry of `source.json`.
fn one_run(log: &Log, o: &MotorOptions) -> Result<(Run, Value)> {
    let t = log.time(o.columns.time.as_deref())?;
    let (tau, used) = motor_torque(log, o)?;
    let speed = match flagged(log, &o.columns.speed, "--speed-col", &SPEED)? {
        Some(k) => Some(log.column(k, Quantity::AngularSpeed, None, None)?),
        None => None,
    };
    let angle = match flagged(log, &o.columns.angle, "--angle-col", &ANGLE)? {
        Some(k) => Some(log.column(k, Quantity::Angle, None, None)?),
        None => None,
    };
    let (index, how) = impact(log, o.impact, &t.values, &tau, angle.as_ref())?;
    let tau_0 = match index {
        Some(0) => {
            return Err(format!(
                "{}: the impact is at the first sample: no samples before it for tau_0",
                log.file
            ))
        }
        Some(i) => tau[..i].iter().sum::<f64>() / i as f64,
        None => 0.0,
    };
    let mut columns = vec![tau
        .iter()
        .map(|&x| o.gear.output_torque(x, tau_0))
        .collect::<Vec<f64>>()];
    if let Some(s) = &speed {
        columns.push(s.values.iter().map(|&w| o.gear.output_speed(w)).collect());
    }
    // A value finite as logged can overflow through the torque constant or the gearbox.
    for (name, c) in [&o.torque_name, &"omega".to_string()].iter().zip(&columns) {
        for (i, &v) in c.iter().enumerate() {
            log.check_finite(i, &format!("`{name}` (through the gearbox)"), v)?;
        }
    }
    let impact = index.map(|i| t.values[i]);
    let file = json!({
        "file": log.file,
        "rows": log.rows.len(),
        "time": {"column": t.header, "unit": t.unit, "factor": t.factor},
        "motor": used,
        "speed": speed.as_ref().map(|c| json!({"column": c.header, "unit": c.unit,
                                               "factor": c.factor})),
        "angle": angle.as_ref().map(|c| json!({"column": c.header, "unit": c.unit,
                                               "factor": c.factor})),
        "impact": how,
        "impact_index": index,
        "impact_time": impact,
        "tau_0": tau_0,
        "motor_peak": tau.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    });
    let run = Run {
        t: t.values,
        impact,
        columns,
    };
    Ok((run, file))
}

/// The motor torque \[N m\], from its own column or from the current times the torque
/// constant, with what was read for `source.json`.
fn motor_torque(log: &Log, o: &MotorOptions) -> Result<(Vec<f64>, Value)> {
    if let Some(k) = flagged(log, &o.columns.torque, "--torque-col", &TORQUE)? {
        if o.columns.current.is_none() {
            let c = log.column(k, Quantity::Torque, None, None)?;
            let used = json!({"torque": c.header, "unit": c.unit, "factor": c.factor});
            return Ok((c.values, used));
        }
    }
    let Some(k) = flagged(log, &o.columns.current, "--current-col", &CURRENT)? else {
        return Err(format!(
            "{}: no motor torque or current column (expected e.g. `torque [mN m]` or \
             `current [A]`, or name one with --torque-col / --current-col; columns: {})",
            log.file,
            log.headers.join(", ")
        ));
    };
    let c = log.column(k, Quantity::Current, None, None)?;
    let Some(kt) = o.torque_constant else {
        return Err(format!(
            "{}: column `{}` is a current: give --torque-constant [N m/A] to make it a torque",
            log.file, c.header
        ));
    };
    let v = c.values.iter().map(|i| i * kt).collect();
    let used = json!({"current": c.header, "unit": c.unit, "factor": c.factor,
                      "torque_constant": kt});
    Ok((v, used))
}

/// The sample of the impact by the rule (`None`: no impact), with how it was found.
fn impact(
    log: &Log,
    rule: ImpactRule,
    t: &[f64],
    tau: &[f64],
    angle: Option<&Column>,
) -> Result<(Option<usize>, Value)> {
    match (rule, angle) {
        (ImpactRule::None, _) => Ok((None, json!({"method": "none"}))),
        (ImpactRule::Detect { angle: a, .. }, Some(c)) => {
            let i = from_angle(&c.values, a).ok_or_else(|| {
                format!(
                    "{}: column `{}` never reaches the impact angle {a} rad (--impact-angle)",
                    log.file, c.header
                )
            })?;
            let how = json!({"method": "encoder", "column": c.header, "angle_rad": a});
            Ok((Some(i), how))
        }
        (ImpactRule::Detect { k, baseline, .. }, None) => {
            let (t0, t1) = (t[0], t[t.len() - 1]);
            let b = baseline.unwrap_or(0.1 * (t1 - t0));
            if !(b.is_finite() && b > 0.0) {
                return Err(format!("--baseline = {b}: allowed > 0 [s]"));
            }
            let n = t.partition_point(|&x| x < t0 + b);
            let i = from_threshold(tau, n, k).map_err(|e| format!("{}: {e}", log.file))?;
            let how = json!({"method": "torque_threshold", "k": k, "baseline_s": b,
                             "baseline_samples": n});
            Ok((Some(i), how))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> MotorOptions {
        MotorOptions {
            gear: Gearbox::default(),
            torque_constant: None,
            impact: ImpactRule::Detect {
                angle: 0.0,
                k: 5.0,
                baseline: None,
            },
            torque_name: "torque".into(),
            columns: MotorColumns::default(),
        }
    }

    #[test]
    fn the_seeds_log_gives_0_48_n_m() {
        // Section 4.3: 0.85 mN m before the impact (at 0.5 s), 7.18 mN m at its peak.
        let mut text = String::from("t [s],torque [mN m],angle [deg]\n");
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let tau = if k < 500 {
                0.85
            } else if k == 650 {
                7.18
            } else {
                3.0
            };
            let angle = (t - 0.5) * 0.818f64.to_degrees();
            text += &format!("{t},{tau},{angle}\n");
        }
        let log = Log::parse("seed.csv", &text).unwrap();
        let (s, src) = import(&[log], &opts()).unwrap();
        let peak = src["peak"]["value"].as_f64().unwrap();
        assert!((peak / 0.48 - 1.0).abs() < 0.005, "{peak}");
        assert!((src["files"][0]["tau_0"].as_f64().unwrap() - 0.85e-3).abs() < 1e-12);
        assert!((src["impact_time"].as_f64().unwrap() - 0.5).abs() < 1e-9);
        assert!((src["peak"]["time"].as_f64().unwrap() - 0.65).abs() < 1e-9);
        assert_eq!(s.columns, ["t", "torque", "torque_std"]);
    }

    #[test]
    fn a_torque_not_finite_through_the_gearbox_is_refused_with_its_line() {
        // 1e308 N m is a finite number; times 0.59 x 128 it is not.
        let log = Log::parse("big.csv", "t [s],torque [N m]\n0,1\n1,1e308\n2,1\n").unwrap();
        let mut o = opts();
        o.impact = ImpactRule::None;
        let e = import(&[log], &o).unwrap_err();
        assert!(
            e.starts_with("big.csv line 3: `torque`") && e.contains("finite"),
            "{e}"
        );
        // Through the unit: 1e308 rev is 6.3e308 rad.
        let log = Log::parse(
            "a.csv",
            "t [s],torque [N m],angle [rev]\n0,1,-1\n1,1,1e308\n",
        );
        let e = import(&[log.unwrap()], &o).unwrap_err();
        assert!(e.starts_with("a.csv line 3: `angle [rev]`"), "{e}");
    }

    #[test]
    fn current_needs_a_torque_constant() {
        let log = Log::parse("c.csv", "time_ms,current_A\n0,0.1\n1,0.1\n2,0.1\n3,2\n").unwrap();
        let e = import(std::slice::from_ref(&log), &opts()).unwrap_err();
        assert!(e.contains("--torque-constant"), "{e}");
        let mut o = opts();
        o.torque_constant = Some(0.01);
        o.impact = ImpactRule::None;
        let (s, _) = import(&[log], &o).unwrap();
        // 2 A x 0.01 N m/A x 0.59 x 128.
        assert!((s.get("torque").unwrap()[3] - 2.0 * 0.01 * 0.59 * 128.0).abs() < 1e-12);
    }
}
