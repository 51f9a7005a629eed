//! The bad-input error of the engine's checks. The key is the caller's name for the value
//! (a scenario key path, or a field name for code that builds worlds by hand).

/// A parameter outside its allowed range: names the key path (a scenario key such as
/// `bodies[2].polygon`), the value given and what is allowed. The CLI exits with code 2.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// Dotted key path.
    pub key: String,
    /// The value given, as text.
    pub value: String,
    /// What is allowed (or what is wrong with the value).
    pub allowed: String,
}

impl ParamError {
    /// An error about `key`.
    pub fn new(key: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        ParamError {
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// `= VALUE: allowed ...` (the part after the key), without doubling "allowed" when the
    /// text already says it.
    pub fn message(&self) -> String {
        if self.allowed.contains("allowed") {
            format!("= {}: {}", self.value, self.allowed)
        } else {
            format!("= {}: allowed {}", self.value, self.allowed)
        }
    }
}

impl std::fmt::Display for ParamError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.key, self.message())
    }
}

impl std::error::Error for ParamError {}
