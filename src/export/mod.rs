//! Everything written from a project: the text report `generate` prints, and the export
//! formats.

mod report;

pub use report::{fidelity_report, report, yarn_summary};
