//! The layout of a run directory's frames, shared by their writer (regolith-io `output`) and
//! their readers (regolith-viz, regolith-photoelastic), so that no side spells a file name or a
//! column list on its own.

/// The files every run directory holds.
pub const RUN_FILES: [&str; 3] = ["scenario.toml", "timeseries.csv", "summary.json"];

/// The checkpoint's file name in a run's temporary directory (regolith-io `checkpoint`):
/// an interrupted run that holds one is kept for `regolith run --resume`.
pub const CHECKPOINT_FILE: &str = "checkpoint.state";

/// The `output.frame_formats` keywords, in the order messages list them: the scenario checks
/// read this list, regolith-io's `output::FRAME_FORMATS` gives each its writer (a test there
/// keeps the two equal).
pub const FRAME_FORMAT_NAMES: [&str; 3] = ["csv", "vtp", "contacts"];

/// The folder of a run directory that holds its frames.
pub const FRAMES_DIR: &str = "frames";

/// Ending of a grain-table frame (`frames/NNNNNN.csv`, [`FRAME_COLUMNS`]).
pub const GRAIN_TABLE_ENDING: &str = ".csv";

/// Ending of a ParaView PolyData frame (`frames/NNNNNN.vtp`).
pub const VTP_ENDING: &str = ".vtp";

/// Ending of a contact table (`frames/NNNNNN_contacts.csv`, [`CONTACT_COLUMNS`]).
pub const CONTACTS_ENDING: &str = "_contacts.csv";

/// The file name of frame `number` in the format whose files end with `ending`
/// (`frame_file(12, CONTACTS_ENDING)` is `000012_contacts.csv`).
pub fn frame_file(number: usize, ending: &str) -> String {
    format!("{number:06}{ending}")
}

/// Columns of a grain-table frame, in original-id order.
pub const FRAME_COLUMNS: [&str; 10] = [
    "id",
    "x",
    "y",
    "vx",
    "vy",
    "omega",
    "radius",
    "fx",
    "fy",
    "contact_force",
];

/// Columns of a contact table (their meaning: regolith-io `output::contacts`).
pub const CONTACT_COLUMNS: [&str; 12] = [
    "kind", "i", "j", "x", "y", "nx", "ny", "fn", "ft", "fx", "fy", "overlap",
];

/// What the time column `t` of a kind's series counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeBase {
    /// Simulated time from the start (no phases).
    Simulated,
    /// Time since the drive phase started (negative while settling), with the axis label.
    Drive(&'static str),
}

/// What a reader of a run directory needs to know of the scenario kind that wrote it (its
/// `scenario = "..."`): regolith-io's kind registry gives it, regolith-viz reads it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RunKind {
    /// The kind's keyword.
    pub name: &'static str,
    /// The columns of its `timeseries.csv`.
    pub columns: Vec<&'static str>,
    /// What its series' time counts.
    pub time: TimeBase,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_files_are_numbered_with_six_digits() {
        assert_eq!(frame_file(12, CONTACTS_ENDING), "000012_contacts.csv");
        assert_eq!(frame_file(1234567, VTP_ENDING), "1234567.vtp");
    }
}
