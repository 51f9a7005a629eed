//! `regolith scenario`: lists and prints the built-in scenarios.

use crate::CliError;
use clap::Subcommand;
use regolith_io::scenario::builtin;

#[derive(Subcommand, Debug)]
pub enum ScenarioAction {
    /// Names of the built-in scenarios.
    List,
    /// A built-in scenario as a complete, commented TOML file.
    Print {
        /// Built-in name.
        name: String,
    },
}

pub fn cmd_scenario(action: ScenarioAction) -> Result<(), CliError> {
    match action {
        ScenarioAction::List => {
            let all = builtin::descriptions();
            // The descriptions start in one column, past the longest name.
            let width = all
                .iter()
                .map(|(n, _)| n.chars().count())
                .max()
                .unwrap_or(0);
            for (name, what) in all {
                outln!("{name:<width$}  {what}");
            }
            Ok(())
        }
        ScenarioAction::Print { name } => match builtin::text(&name) {
            Some(t) => {
                out!("{t}");
                Ok(())
            }
            None => Err(CliError::Input(format!(
                "no built-in scenario `{name}`; built-ins: {}",
                builtin::names().join(", ")
            ))),
        },
    }
}
