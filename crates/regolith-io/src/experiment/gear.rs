//! The motor's gearbox and the seed's Eq. 4.1: tau_p = eta (tau - tau_0) / r_gear, with
//! r_gear = 1 / ratio (the seed's Maxon EC22 with a 128:1 head, efficiency at most 59 %).

use super::Result;

/// The seed's gear head reduction (128:1, section 4.2).
pub const SEED_RATIO: f64 = 128.0;
/// The seed's gearbox efficiency (maximum 59 %, section 4.3).
pub const SEED_EFFICIENCY: f64 = 0.59;

/// A gearbox between the motor and the appendage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gearbox {
    /// Reduction ratio (motor turns per output turn), > 0.
    pub ratio: f64,
    /// Efficiency, in (0, 1].
    pub efficiency: f64,
}

impl Default for Gearbox {
    fn default() -> Self {
        Gearbox {
            ratio: SEED_RATIO,
            efficiency: SEED_EFFICIENCY,
        }
    }
}

impl Gearbox {
    /// A checked gearbox; the messages name the flags.
    pub fn new(ratio: f64, efficiency: f64) -> Result<Gearbox> {
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(format!(
                "--gear-ratio = {ratio}: allowed > 0 (motor turns per output turn; the seed's 128)"
            ));
        }
        if !(efficiency.is_finite() && efficiency > 0.0 && efficiency <= 1.0) {
            return Err(format!(
                "--efficiency = {efficiency}: allowed (0, 1] (the seed's 0.59)"
            ));
        }
        Ok(Gearbox { ratio, efficiency })
    }

    /// Eq. 4.1: the torque on the appendage of a motor torque `tau` above the no-load torque
    /// `tau_0` [N m].
    pub fn output_torque(&self, tau: f64, tau_0: f64) -> f64 {
        let r_gear = 1.0 / self.ratio;
        self.efficiency * (tau - tau_0) / r_gear
    }

    /// The output shaft's angular speed of a motor speed [rad/s].
    pub fn output_speed(&self, motor: f64) -> f64 {
        motor / self.ratio
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_4_1_reproduces_the_seed() {
        // Section 4.3: tau_max = 7.18 mN m, tau_0 = 0.85 mN m -> tau_p = 0.48 N m.
        let tau_p = Gearbox::default().output_torque(7.18e-3, 0.85e-3);
        assert!((tau_p / 0.48 - 1.0).abs() < 0.005, "{tau_p}");
        // The speeds: 500 rpm at the motor is 0.409 rad/s after the reduction.
        let w = Gearbox::default().output_speed(500.0 * 2.0 * std::f64::consts::PI / 60.0);
        assert!((w - 0.409).abs() < 0.001, "{w}");
    }

    #[test]
    fn refuses_bad_constants() {
        assert!(Gearbox::new(0.0, 0.5).unwrap_err().contains("--gear-ratio"));
        assert!(Gearbox::new(-3.0, 0.5).is_err());
        assert!(Gearbox::new(128.0, 0.0)
            .unwrap_err()
            .contains("--efficiency"));
        assert!(Gearbox::new(128.0, 1.2).is_err());
        assert!(Gearbox::new(128.0, 1.0).is_ok());
    }
}
