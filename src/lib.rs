//! shadergrade: a shader test framework and grader for GPU-rendering courses.
//!
//! The pipeline is laid out by stage: [`frontend`] reads the lab's OpenGL GLSL and
//! validates it with naga; [`compare`] diffs rendered faces on the CPU.

pub mod batch;
pub mod bench;
pub mod compare;
pub mod frontend;
pub mod grading;
pub mod image;
pub mod plot;
pub mod render;
pub mod report;
pub mod study;
