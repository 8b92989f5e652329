//! The renderer: device, scenes, programs, passes and read-back. It never compares: it
//! returns float images, and [`crate::compare`] judges them.

pub mod clock;
pub mod cube;
pub mod device;
pub mod emulate;
pub mod mesh;
pub mod passes;
pub mod program;
pub mod scene;
pub mod target;
pub mod textures;

pub use device::{AdapterSummary, BackendChoice, DeviceError, Gpu};
pub use program::{BindError, Program, ProgramError, Value, Values};
pub use scene::{GpuScene, SceneSpec};
pub use target::Target;
