//! Rolling resistance (seed Eq. 2.12-2.13): a spring-dashpot moment on the relative rolling
//! angle, M_r = -(K_r th_r + C_r th_r'), capped at mu_r R_eff |F_n|; at the cap the angle is
//! reset to the sliding value, like the tangential spring.

/// Rolling-resistance parameters. `K_r = kr_coef * R_eff^2` so one coefficient serves every
/// grain size (Ai et al. 2011 suggest kr_coef = 2.25 K_n mu_r^2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rolling {
    /// Rolling friction coefficient mu_r (0 disables rolling resistance).
    pub mu_r: f64,
    /// K_r / R_eff^2 [N/m].
    pub kr_coef: f64,
    /// Rolling damping C_r [N m s].
    pub cr: f64,
}

impl Rolling {
    /// No rolling resistance.
    pub const NONE: Rolling = Rolling {
        mu_r: 0.0,
        kr_coef: 0.0,
        cr: 0.0,
    };

    /// The default stiffness of Ai et al. (2011) for normal stiffness `kn`.
    pub fn with_default_stiffness(mu_r: f64, kn: f64) -> Self {
        Rolling {
            mu_r,
            kr_coef: 2.25 * kn * mu_r * mu_r,
            cr: 0.0,
        }
    }

    /// True when the moment is non-zero for some contact.
    pub fn enabled(&self) -> bool {
        self.mu_r > 0.0
    }

    /// Rolling moment on i (j gets the opposite), updating the rolling angle `theta`.
    #[inline(always)]
    pub fn moment(&self, roll_rate: f64, reff: f64, normal: f64, dt: f64, theta: &mut f64) -> f64 {
        let kr = self.kr_coef * reff * reff;
        let th = *theta + roll_rate * dt;
        let trial = -(kr * th + self.cr * roll_rate);
        let cap = self.mu_r * reff * normal;
        let sliding = trial.abs() > cap;
        let m = if sliding {
            if trial >= 0.0 {
                cap
            } else {
                -cap
            }
        } else {
            trial
        };
        let inv_kr = if kr > 0.0 { 1.0 / kr } else { 0.0 };
        *theta = if sliding {
            -(m + self.cr * roll_rate) * inv_kr
        } else {
            th
        };
        m
    }
}
