//! Analytic verification suite shared by `cargo test` and `regolith validate`: each case runs a
//! small simulation and compares a measured figure with theory.

/// One verification result.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// Case name (e.g. `restitution_e0.3`).
    pub case: String,
    /// Theoretical value.
    pub expected: f64,
    /// Measured value.
    pub measured: f64,
    /// Error as defined by the case (relative unless the note says otherwise).
    pub error: f64,
    /// Allowed error.
    pub tolerance: f64,
    /// True when `error <= tolerance`.
    pub ok: bool,
    /// What is compared, with units.
    pub note: String,
}

/// Names of the case groups `run` accepts.
pub fn case_names() -> Vec<&'static str> {
    Vec::new()
}

/// Runs one case group (or all with `None`); unknown names give `None`.
pub fn run(case: Option<&str>) -> Option<Vec<Check>> {
    match case {
        None => Some(Vec::new()),
        Some(_) => None,
    }
}
