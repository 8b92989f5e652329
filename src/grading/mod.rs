//! Grading: tasks as data, run on a device, judged by the comparison. Nothing here prints;
//! the CLI turns results into output and exit codes.

pub mod corpus;
pub mod data;
pub mod golden;
pub mod method;
pub mod mistakes;
pub mod outcome;
pub mod run;
pub mod sets;
pub mod task;

pub use data::GraderData;
pub use outcome::{Status, TaskResult};
pub use run::{Expected, Grader};
pub use task::TaskSpec;
