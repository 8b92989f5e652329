//! Render targets and their read-back.
//!
//! Colour targets are `Rgba16Float`: filterable, so a rendered cube map can be sampled, and
//! float, so NaN and Inf written by a shader survive to the CPU where the comparison sees
//! them (an 8-bit target would hide them).

use crate::image::FloatImage;

use super::device::Gpu;

pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The sample counts a target can have: WebGPU guarantees 1 and 4 for these formats, and
/// nothing else.
pub const SAMPLE_COUNTS: [u32; 2] = [1, 4];

/// One layer's multisampled attachments and the texture they resolve into.
struct Multisampled {
    color: wgpu::Texture,
    depth: wgpu::Texture,
    resolved: wgpu::Texture,
}

/// A colour texture with `layers` layers (6 for a cube map) and a depth texture to match.
///
/// wgpu's GL backend makes every square six-layer texture a GL cube map and cannot copy a
/// cube map to a buffer or to another texture (wgpu-hal 30 logs "Not implemented yet:
/// cubemap texture copy to buffer" and copies nothing). On GL a cube target therefore gets
/// a seventh, unused layer, which keeps it a plain 2D array that reads back; sampling it
/// as a cube goes through a copy into a real cube texture ([`Target::cube_view`]).
///
/// A multisampled target draws into one multisampled colour and depth texture per layer
/// (WebGPU has no multisampled arrays), resolves at the end of every pass into a texture of
/// one layer, and [`Target::end_layer_pass`] copies that into `color`'s layer. The resolve
/// does not go straight into the layer because lavapipe (Mesa 22.3) resolves into a view
/// of layer N > 0 of an array without writing it: five of six faces came back empty. The
/// multisampled textures are kept, so a later pass that loads a layer sees its samples.
pub struct Target {
    pub color: wgpu::Texture,
    pub depth: wgpu::Texture,
    pub size: u32,
    pub height: u32,
    pub layers: u32,
    pub samples: u32,
    /// What a pass that does not load clears the colour to: black, or transparent black
    /// for images of values, whose alpha then says where something was drawn.
    pub clear: wgpu::Color,
    /// Per layer, the multisampled colour and depth textures (empty with one sample).
    multisampled: Vec<Multisampled>,
}

impl Target {
    pub fn new(gpu: &Gpu, label: &str, width: u32, height: u32, layers: u32) -> Target {
        Target::multisampled(gpu, label, width, height, layers, 1)
    }

    /// A target drawn with `samples` samples per pixel (1 or 4, see [`SAMPLE_COUNTS`]).
    pub fn multisampled(
        gpu: &Gpu,
        label: &str,
        width: u32,
        height: u32,
        layers: u32,
        samples: u32,
    ) -> Target {
        let allocated = if gpu.backend == wgpu::Backend::Gl && layers == 6 && width == height {
            7
        } else {
            layers
        };
        let extent = |layers| wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: layers,
        };
        let texture = |layers, samples, format, usage| {
            gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent(layers),
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            allocated,
            1,
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::COPY_DST,
        );
        // With several samples the depth test runs on the multisampled depth; the
        // single-sample one is only a placeholder of one layer.
        let depth = texture(
            if samples > 1 { 1 } else { allocated },
            1,
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let multisampled = if samples > 1 {
            (0..layers)
                .map(|_| Multisampled {
                    color: texture(
                        1,
                        samples,
                        COLOR_FORMAT,
                        wgpu::TextureUsages::RENDER_ATTACHMENT,
                    ),
                    depth: texture(
                        1,
                        samples,
                        DEPTH_FORMAT,
                        wgpu::TextureUsages::RENDER_ATTACHMENT,
                    ),
                    resolved: texture(
                        1,
                        1,
                        COLOR_FORMAT,
                        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                    ),
                })
                .collect()
        } else {
            Vec::new()
        };
        Target {
            color,
            depth,
            size: width,
            height,
            layers,
            samples,
            clear: wgpu::Color::BLACK,
            multisampled,
        }
    }

    /// Begins a render pass into one layer, cleared to [`Target::clear`] and far depth or `load`ed as
    /// earlier passes left it. With several samples it draws into the layer's multisampled
    /// textures; call [`Target::end_layer_pass`] once the pass is dropped.
    pub fn begin_layer_pass<'encoder>(
        &self,
        encoder: &'encoder mut wgpu::CommandEncoder,
        layer: u32,
        load: bool,
        label: &str,
    ) -> wgpu::RenderPass<'encoder> {
        let (color, resolve, depth) = match self.multisampled.get(layer as usize) {
            Some(m) => (
                m.color.create_view(&Default::default()),
                Some(m.resolved.create_view(&Default::default())),
                m.depth.create_view(&Default::default()),
            ),
            None => (
                Target::layer_view(&self.color, layer),
                None,
                Target::layer_view(&self.depth, layer),
            ),
        };
        let (color_load, depth_load) = if load {
            (wgpu::LoadOp::Load, wgpu::LoadOp::Load)
        } else {
            (wgpu::LoadOp::Clear(self.clear), wgpu::LoadOp::Clear(1.0))
        };
        encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(label),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &color,
                depth_slice: None,
                resolve_target: resolve.as_ref(),
                ops: wgpu::Operations {
                    load: color_load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth,
                depth_ops: Some(wgpu::Operations {
                    load: depth_load,
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    /// Completes a pass of [`Target::begin_layer_pass`]: with several samples, copies the
    /// resolved layer into `color`.
    pub fn end_layer_pass(&self, encoder: &mut wgpu::CommandEncoder, layer: u32) {
        let Some(m) = self.multisampled.get(layer as usize) else {
            return;
        };
        encoder.copy_texture_to_texture(
            m.resolved.as_image_copy(),
            layer_of(&self.color, layer),
            wgpu::Extent3d {
                width: self.size,
                height: self.height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// A view of one layer, for rendering into it.
    pub fn layer_view(texture: &wgpu::Texture, layer: u32) -> wgpu::TextureView {
        texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2),
            base_array_layer: layer,
            array_layer_count: Some(1),
            ..Default::default()
        })
    }

    /// The colour texture seen as a cube map, for sampling. On GL this is a copy (see the
    /// type's documentation), so call it after the faces are rendered.
    pub fn cube_view(&self, gpu: &Gpu) -> wgpu::TextureView {
        let cube = wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            array_layer_count: Some(6),
            ..Default::default()
        };
        if self.color.depth_or_array_layers() == 6 {
            return self.color.create_view(&cube);
        }
        let copy = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cube copy"),
            size: wgpu::Extent3d {
                width: self.size,
                height: self.height,
                depth_or_array_layers: 6,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        for layer in 0..6 {
            encoder.copy_texture_to_texture(
                layer_of(&self.color, layer),
                layer_of(&copy, layer),
                wgpu::Extent3d {
                    width: self.size,
                    height: self.height,
                    depth_or_array_layers: 1,
                },
            );
        }
        gpu.queue.submit([encoder.finish()]);
        copy.create_view(&cube)
    }

    /// Reads every layer back as linear float images.
    pub fn read(&self, gpu: &Gpu) -> Vec<FloatImage> {
        read_layers(gpu, &self.color, self.size, self.height, self.layers)
    }
}

/// One whole layer of a texture, as a copy's source or destination.
fn layer_of(texture: &wgpu::Texture, layer: u32) -> wgpu::TexelCopyTextureInfo<'_> {
    wgpu::TexelCopyTextureInfo {
        texture,
        mip_level: 0,
        origin: wgpu::Origin3d {
            x: 0,
            y: 0,
            z: layer,
        },
        aspect: wgpu::TextureAspect::All,
    }
}

/// Copies `layers` layers of an `Rgba16Float` texture to the CPU.
pub fn read_layers(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
    layers: u32,
) -> Vec<FloatImage> {
    let texel = 8u32;
    let unpadded = width * texel;
    let row =
        unpadded.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let layer_bytes = u64::from(row) * u64::from(height);
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: layer_bytes * u64::from(layers),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    for layer in 0..layers {
        encoder.copy_texture_to_buffer(
            layer_of(texture, layer),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: layer_bytes * u64::from(layer),
                    bytes_per_row: Some(row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    gpu.wait();
    let data = slice
        .get_mapped_range()
        .expect("the read-back buffer was mapped for reading just above");
    let mut images = Vec::with_capacity(layers as usize);
    for layer in 0..layers as usize {
        let mut pixels = Vec::with_capacity((width * height) as usize);
        for y in 0..height as usize {
            let start = layer * layer_bytes as usize + y * row as usize;
            let bytes = &data[start..start + unpadded as usize];
            for texel in bytes.chunks_exact(8) {
                let value =
                    |i: usize| half::f16::from_le_bytes([texel[2 * i], texel[2 * i + 1]]).to_f32();
                pixels.push([value(0), value(1), value(2), value(3)]);
            }
        }
        images.push(FloatImage {
            width,
            height,
            pixels,
        });
    }
    drop(data);
    buffer.unmap();
    images
}

/// Uploads float images as an `Rgba16Float` texture with `layers` layers (6 for a cube).
pub fn upload(gpu: &Gpu, label: &str, images: &[FloatImage]) -> wgpu::Texture {
    let (width, height) = (images[0].width, images[0].height);
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: images.len() as u32,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOR_FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (layer, image) in images.iter().enumerate() {
        let bytes: Vec<u8> = image
            .pixels
            .iter()
            .flat_map(|p| p.iter().flat_map(|&c| half::f16::from_f32(c).to_le_bytes()))
            .collect();
        gpu.queue.write_texture(
            layer_of(&texture, layer as u32),
            &bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(width * 8),
                rows_per_image: Some(height),
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
    texture
}
