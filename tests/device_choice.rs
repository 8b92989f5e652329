//! The automatic backend choice (issue 20): on a machine whose Vulkan adapter is a CPU
//! driver (lavapipe) and which has OpenGL too, it takes GL (llvmpipe is the faster CPU
//! driver, docs/performance.md), and every device says why it is the one.

use shadergrade::render::{BackendChoice, Gpu};

#[test]
fn the_automatic_choice_takes_gl_over_lavapipe_and_says_why() {
    // This file's one test: the process's environment is its own.
    std::env::remove_var("WGPU_BACKEND");
    let vulkan = Gpu::open(BackendChoice::Vulkan);
    let gl = Gpu::open(BackendChoice::Gl);
    let auto = Gpu::open(BackendChoice::Auto).expect("a device");
    if let Ok(gl) = &gl {
        assert_eq!(gl.adapter.chosen, "asked for: gl");
    }
    match (&vulkan, &gl) {
        (Ok(vulkan), Ok(_)) if vulkan.adapter.device_type == "Cpu" => {
            assert_eq!(vulkan.adapter.chosen, "asked for: vulkan");
            assert_eq!(auto.adapter.backend, "gl", "{}", auto.adapter.chosen);
            assert!(
                auto.adapter.chosen.contains("over lavapipe"),
                "{}",
                auto.adapter.chosen
            );
        }
        (Ok(vulkan), _) if vulkan.adapter.device_type != "Cpu" => {
            assert_eq!(auto.adapter.backend, "vulkan", "{}", auto.adapter.chosen);
            assert!(auto.adapter.chosen.starts_with("automatic"));
        }
        _ => assert!(auto.adapter.chosen.starts_with("automatic")),
    }
    std::env::set_var("WGPU_BACKEND", "vulkan");
    let from_env = Gpu::open(BackendChoice::Auto);
    if vulkan.is_ok() {
        assert_eq!(from_env.unwrap().adapter.chosen, "WGPU_BACKEND=vulkan");
    }
}
