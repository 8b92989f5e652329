//! The GPU: wgpu, headless, on whatever backend the machine has.

use std::fmt;
use std::str::FromStr;

/// Which wgpu backend to use; `Auto` tries Vulkan, then GL, then Metal and DX12, and takes
/// GL over a Vulkan adapter that is a CPU driver (lavapipe).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendChoice {
    #[default]
    Auto,
    Vulkan,
    Gl,
    Metal,
    Dx12,
}

impl FromStr for BackendChoice {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "auto" | "" => Ok(BackendChoice::Auto),
            "vulkan" | "vk" => Ok(BackendChoice::Vulkan),
            "gl" | "gles" | "opengl" => Ok(BackendChoice::Gl),
            "metal" | "mtl" => Ok(BackendChoice::Metal),
            "dx12" | "d3d12" => Ok(BackendChoice::Dx12),
            other => Err(format!(
                "unknown backend `{other}`; use vulkan, gl, metal or dx12"
            )),
        }
    }
}

impl fmt::Display for BackendChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BackendChoice::Auto => "auto",
            BackendChoice::Vulkan => "vulkan",
            BackendChoice::Gl => "gl",
            BackendChoice::Metal => "metal",
            BackendChoice::Dx12 => "dx12",
        })
    }
}

impl BackendChoice {
    /// The choice from `WGPU_BACKEND`, when it is set and names one backend.
    pub fn from_env() -> Option<BackendChoice> {
        std::env::var("WGPU_BACKEND")
            .ok()
            .and_then(|v| v.parse().ok())
    }

    fn candidates(self) -> Vec<wgpu::Backends> {
        match self {
            BackendChoice::Auto => vec![
                wgpu::Backends::VULKAN,
                wgpu::Backends::GL,
                wgpu::Backends::METAL,
                wgpu::Backends::DX12,
            ],
            BackendChoice::Vulkan => vec![wgpu::Backends::VULKAN],
            BackendChoice::Gl => vec![wgpu::Backends::GL],
            BackendChoice::Metal => vec![wgpu::Backends::METAL],
            BackendChoice::Dx12 => vec![wgpu::Backends::DX12],
        }
    }
}

/// The adapter a report names: which device, driver and backend drew the pictures.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct AdapterSummary {
    pub name: String,
    pub driver: String,
    pub driver_info: String,
    pub backend: String,
    pub device_type: String,
    /// Why this backend: asked for, or the automatic choice and its reason.
    #[serde(default)]
    pub chosen: String,
}

impl fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let driver: Vec<&str> = [self.driver.as_str(), self.driver_info.as_str()]
            .into_iter()
            .filter(|part| !part.is_empty())
            .collect();
        write!(f, "{} ({}, {})", self.name, driver.join(" "), self.backend)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum DeviceError {
    #[error("no GPU adapter found for {tried}. {hint}")]
    NoAdapter { tried: String, hint: String },
    #[error("the adapter {adapter} refused to open a device: {message}")]
    RequestDevice { adapter: String, message: String },
}

/// An open device and its queue.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter: AdapterSummary,
    pub limits: wgpu::Limits,
    pub features: wgpu::Features,
    pub backend: wgpu::Backend,
    /// The emulation's compaction passes, which depend on nothing of a program: compiled
    /// once per device and shared by every emulated program on it.
    pub(crate) compaction: std::sync::OnceLock<std::sync::Arc<super::emulate::Compaction>>,
    /// The emulation's scratch buffers by name, shared by every emulated program on the
    /// device (one queue runs their updates in order), so that memory stays bounded by
    /// the largest chunk, not by the number of programs.
    pub(crate) scratch: std::sync::Mutex<std::collections::HashMap<&'static str, wgpu::Buffer>>,
}

fn install_hint() -> String {
    if cfg!(target_os = "linux") {
        "Install Mesa's CPU drivers, which need no GPU: `sudo apt-get install mesa-vulkan-drivers` (Vulkan, lavapipe) or `libegl-mesa0 libgl1-mesa-dri` (OpenGL, llvmpipe).".into()
    } else if cfg!(target_os = "windows") {
        "Update the graphics driver, or install a Vulkan driver; DX12 ships with Windows 10 and later.".into()
    } else if cfg!(target_os = "macos") {
        "Metal ships with macOS 10.13 and later; check that the machine is not a VM without graphics.".into()
    } else {
        "Install a Vulkan or OpenGL driver for this machine.".into()
    }
}

/// The Mesa version a driver names (`Mesa 20.3.5 (LLVM 11.0.1)`), as (major, minor).
fn mesa_version(driver_info: &str) -> Option<(u32, u32)> {
    let after = &driver_info[driver_info.find("Mesa ")? + "Mesa ".len()..];
    let mut numbers = after.split(|c: char| !c.is_ascii_digit());
    Some((numbers.next()?.parse().ok()?, numbers.next()?.parse().ok()?))
}

/// Mesa's lavapipe before 21 (Debian 11 ships 20.3, which calls itself "not a conformant
/// vulkan implementation") crashes the grader with a segmentation fault; llvmpipe GL of
/// the same Mesa grades right. An automatic choice passes it over.
fn old_lavapipe(info: &wgpu::AdapterInfo) -> bool {
    info.backend == wgpu::Backend::Vulkan
        && info.device_type == wgpu::DeviceType::Cpu
        && mesa_version(&info.driver_info).is_some_and(|version| version < (21, 0))
}

/// The adapter of one backend, if the machine has one.
fn request_adapter(backends: wgpu::Backends) -> Option<wgpu::Adapter> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        flags: wgpu::InstanceFlags::empty(),
        memory_budget_thresholds: Default::default(),
        backend_options: wgpu::BackendOptions::from_env_or_default(),
        display: None,
    });
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        // The grader is trusted code that wants the adapter's real limits.
        apply_limit_buckets: false,
    }))
    .ok()
}

/// Vulkan, Metal, DX12 and WebGPU always filter across cube-map face edges; GL does so only
/// with `GL_TEXTURE_CUBE_MAP_SEAMLESS`, which wgpu-hal 30 never enables. Without it every
/// face seam shows as a line in a reflection rendered on GL, and the same shader would grade
/// differently on the two backends. The flag is global state of the one context wgpu uses
/// and wgpu never touches it, so setting it once here is safe.
#[cfg(not(any(target_os = "macos", target_os = "ios", target_arch = "wasm32")))]
fn enable_seamless_cube_maps(device: &wgpu::Device) {
    use glow::HasContext;
    // SAFETY: the hal device is only used to set a GL capability that wgpu does not track.
    unsafe {
        if let Some(hal) = device.as_hal::<wgpu::hal::api::Gles>() {
            let gl = hal.context().lock();
            gl.enable(glow::TEXTURE_CUBE_MAP_SEAMLESS);
        }
    }
}

#[cfg(any(target_os = "macos", target_os = "ios", target_arch = "wasm32"))]
fn enable_seamless_cube_maps(_device: &wgpu::Device) {}

/// Why the automatic choice passes over lavapipe for llvmpipe GL where both are there.
const OVER_LAVAPIPE: &str =
    "automatic: llvmpipe GL over lavapipe (Vulkan), both CPU drivers: GL draws the same images faster";

/// Whether the automatic choice takes `adapter` over a Vulkan CPU driver (`cpu`), and why:
/// OpenGL on the CPU too (llvmpipe, measured faster than lavapipe), or a GPU; either must
/// run compute shaders, which the emulated stages are. Another CPU driver is not taken.
fn over_cpu_vulkan(cpu: &wgpu::AdapterInfo, adapter: &wgpu::Adapter) -> Option<String> {
    let info = adapter.get_info();
    let compute = adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS);
    match (compute, info.device_type) {
        (false, _) => None,
        (true, wgpu::DeviceType::Cpu) if info.backend == wgpu::Backend::Gl => {
            Some(OVER_LAVAPIPE.to_owned())
        }
        (true, wgpu::DeviceType::Cpu) => None,
        // wgpu's GL backend calls an unknown renderer `Other`, discrete GPUs among them.
        (true, _) => Some(format!(
            "automatic: {} ({:?}, a GPU) over {} (Vulkan on the CPU)",
            info.name, info.backend, cpu.name
        )),
    }
}

impl Gpu {
    /// Opens a headless device. An explicit choice wins over `WGPU_BACKEND`, which wins over
    /// the automatic order. The automatic choice passes over lavapipe (Vulkan on the CPU)
    /// for OpenGL where the machine has it: on a CPU, llvmpipe GL is the faster driver.
    pub fn open(choice: BackendChoice) -> Result<Gpu, DeviceError> {
        let (choice, asked) = match (choice, BackendChoice::from_env()) {
            (BackendChoice::Auto, Some(env)) => (env, format!("WGPU_BACKEND={env}")),
            (BackendChoice::Auto, None) => (BackendChoice::Auto, String::new()),
            (explicit, _) => (explicit, format!("asked for: {explicit}")),
        };
        let auto = choice == BackendChoice::Auto;
        // The backends tried, and the adapters passed over with why.
        let mut tried = Vec::new();
        let mut passed_over = Vec::new();
        let mut cpu_vulkan: Option<wgpu::Adapter> = None;
        for backends in choice.candidates() {
            tried.push(format!("{backends:?}"));
            let Some(adapter) = request_adapter(backends) else {
                continue;
            };
            let info = adapter.get_info();
            if auto && old_lavapipe(&info) {
                passed_over.push(format!(
                    "{} ({}): Mesa before 21",
                    info.name, info.driver_info
                ));
                continue;
            }
            if auto
                && cpu_vulkan.is_none()
                && info.backend == wgpu::Backend::Vulkan
                && info.device_type == wgpu::DeviceType::Cpu
            {
                cpu_vulkan = Some(adapter);
                continue;
            }
            let reason = match (&cpu_vulkan, asked.is_empty()) {
                (Some(cpu), _) => match over_cpu_vulkan(&cpu.get_info(), &adapter) {
                    Some(reason) => reason,
                    None => {
                        passed_over.push(format!(
                            "{} ({:?}): no compute shaders, or not known to be faster",
                            info.name, info.backend
                        ));
                        continue;
                    }
                },
                (None, true) => {
                    "automatic: the first backend that works (Vulkan, then GL, Metal, DX12)"
                        .to_owned()
                }
                (None, false) => asked.clone(),
            };
            match Gpu::from_adapter(&adapter, reason) {
                Ok(gpu) => return Ok(gpu),
                Err(error) if cpu_vulkan.is_none() => return Err(error),
                Err(error) => passed_over.push(error.to_string()),
            }
        }
        if let Some(adapter) = cpu_vulkan {
            let name = adapter.get_info().name;
            let reason = if passed_over.is_empty() {
                format!("automatic: {name} (Vulkan on the CPU), the only adapter")
            } else {
                format!(
                    "automatic: {name} (Vulkan on the CPU), no faster adapter ({})",
                    passed_over.join("; ")
                )
            };
            return Gpu::from_adapter(&adapter, reason);
        }
        tried.extend(passed_over);
        Err(DeviceError::NoAdapter {
            tried: tried.join(", "),
            hint: install_hint(),
        })
    }

    fn from_adapter(adapter: &wgpu::Adapter, chosen: String) -> Result<Gpu, DeviceError> {
        let info = adapter.get_info();
        let summary = AdapterSummary {
            name: info.name.clone(),
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
            backend: format!("{:?}", info.backend).to_lowercase(),
            device_type: format!("{:?}", info.device_type),
            chosen,
        };
        // Ask for what the adapter has: big scenes need big buffers, and the benchmark
        // wants timestamps where they exist.
        let limits = adapter.limits();
        let features = adapter.features()
            & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shadergrade"),
            required_features: features,
            required_limits: limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| DeviceError::RequestDevice {
            adapter: summary.to_string(),
            message: e.to_string(),
        })?;
        if info.backend == wgpu::Backend::Gl {
            enable_seamless_cube_maps(&device);
        }
        Ok(Gpu {
            device,
            queue,
            adapter: summary,
            limits,
            features,
            backend: info.backend,
            compaction: std::sync::OnceLock::new(),
            scratch: Default::default(),
        })
    }

    /// Waits for all submitted work.
    pub fn wait(&self) {
        // A lost device shows up as errors on the next use; waiting cannot fail otherwise.
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesa_versions_are_read_from_driver_info() {
        assert_eq!(mesa_version("Mesa 20.3.5 (LLVM 11.0.1)"), Some((20, 3)));
        assert_eq!(
            mesa_version("4.5 (Core Profile) Mesa 22.3.6"),
            Some((22, 3))
        );
        assert_eq!(mesa_version("NVIDIA 550.54"), None);
    }
}
