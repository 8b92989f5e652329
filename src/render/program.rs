//! Programs: shaders from the front end linked the way GL links them (by name), turned into
//! wgpu pipelines, and bound to scene values by name.

use std::borrow::Cow;
use std::collections::{BTreeMap, HashMap};

use glam::{Mat4, Vec3, Vec4};
use wgpu::util::DeviceExt;

use crate::frontend::declarations::Direction;
use crate::frontend::reflect::{Reflection, Texture, UniformBlock};
use crate::frontend::rewrite::assign_locations;
use crate::frontend::{
    CompiledShader, Diagnostic, Diagnostics, FrontendError, LinkPlan, ParsedShader, Stage,
    StageForm,
};

use super::device::Gpu;
use super::mesh::ATTRIBUTES;
use super::target::{COLOR_FORMAT, DEPTH_FORMAT};

#[derive(Debug, thiserror::Error)]
pub enum ProgramError {
    /// The student's shader or the link between two shaders is wrong.
    #[error(transparent)]
    Shader(#[from] FrontendError),
    /// wgpu refused what naga accepted: the grader's fault, or a device limit.
    #[error("the device refused the {what}: {message}")]
    Device { what: String, message: String },
}

/// A value the scene offers to shaders by name.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float(f32),
    Int(i32),
    Bool(bool),
    Vec3(Vec3),
    Vec4(Vec4),
    Mat4(Mat4),
    Mat4Array(Vec<Mat4>),
}

/// Scene values by uniform name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Values(pub BTreeMap<String, Value>);

impl Values {
    pub fn set(&mut self, name: &str, value: Value) -> &mut Self {
        self.0.insert(name.to_owned(), value);
        self
    }

    pub fn merged(&self, other: &Values) -> Values {
        let mut merged = self.clone();
        merged
            .0
            .extend(other.0.iter().map(|(k, v)| (k.clone(), v.clone())));
        merged
    }
}

/// A texture and its sampler, offered by name.
#[derive(Clone, Copy)]
pub struct BoundTexture<'a> {
    pub view: &'a wgpu::TextureView,
    pub sampler: &'a wgpu::Sampler,
}

#[derive(Debug, thiserror::Error)]
pub enum BindError {
    #[error("{what} exceed the device's storage-binding limit of {limit} MiB; the scene is too large for this device")]
    TooLarge { what: String, limit: u64 },
    #[error("the {stage} shader declares the uniform `{name}`, which the scene does not provide; it provides {offered}")]
    MissingUniform {
        stage: Stage,
        name: String,
        offered: String,
    },
    #[error(
        "the {stage} shader declares `{name}` as `{declared}`, but the scene provides a {provided}"
    )]
    WrongType {
        stage: Stage,
        name: String,
        declared: String,
        provided: String,
    },
    #[error("the {stage} shader samples `{name}`, a texture the scene does not provide; it provides {offered}")]
    MissingTexture {
        stage: Stage,
        name: String,
        offered: String,
    },
    #[error("`{program}` was built for {program_samples} sample(s) per pixel but draws into a target with {target_samples}")]
    SampleCount {
        program: String,
        program_samples: u32,
        target_samples: u32,
    },
    #[error("`{program}` takes primitives of {program_corners} vertices (3: triangles, 1: points), but the mesh has {mesh_corners}")]
    Primitives {
        program: String,
        program_corners: u32,
        mesh_corners: u32,
    },
    #[error(
        "`{program}` draws into one target per fragment shader ({fragments}), not into {targets}"
    )]
    Targets {
        program: String,
        fragments: usize,
        targets: usize,
    },
}

/// The vertex attributes scenes offer, at fixed locations.
pub fn attribute_locations() -> HashMap<String, u32> {
    ATTRIBUTES
        .iter()
        .enumerate()
        .map(|(i, (name, ..))| (name.to_string(), i as u32))
        .collect()
}

fn link_error(
    file: &crate::frontend::SourceFile,
    range: std::ops::Range<usize>,
    message: String,
    note: String,
) -> FrontendError {
    FrontendError::Invalid(Diagnostics {
        file: file.clone(),
        items: vec![Diagnostic::error(message)
            .with_primary(range, "")
            .with_note(note)],
    })
}

/// A plain input that the previous stage writes as a member of a block with an instance
/// name, which links only to an input block of that name: said on the reader's input where
/// a student wrote it, else on the writer's member (the framework's file is not the
/// student's to change).
fn member_of_named_block(
    previous: &ParsedShader,
    reader: &ParsedShader,
    input: &crate::frontend::declarations::Varying,
) -> Option<FrontendError> {
    if input.block.is_some() {
        return None;
    }
    let declarations = &previous.declarations;
    let (member, block) = declarations.varyings(Direction::Out).find_map(|v| {
        let block = &declarations.interface_blocks[v.block?];
        (v.member_name() == input.key && block.instance.is_some()).then_some((v, block))
    })?;
    let (from, to) = (previous.stage, reader.stage);
    let message = format!(
        "the {to} shader reads `{}`, which the {from} shader writes only inside the block `{}`",
        input.key, block.name
    );
    Some(if reader.student {
        link_error(
            &reader.file,
            input.range.clone(),
            message,
            format!(
                "a block with an instance name links only to an input block of the same name: read it through `in {} {{ ... }}` here, as the {from} shader declares it",
                block.name
            ),
        )
    } else {
        link_error(
            &previous.file,
            member.range.clone(),
            message,
            format!(
                "a block with an instance name links only to an input block of the same name: write it as a plain `out {} {};`, or leave the block without an instance name (`out {} {{ ... }};`), whose members link by their own names",
                input.type_text, input.key, block.name
            ),
        )
    })
}

/// Links a chain of stages the way GL links a program: each stage's inputs take the
/// locations of the previous stage's outputs of the same name; textures and uniform blocks
/// of the same name share a binding. Returns one plan per stage.
pub fn link(stages: &[&ParsedShader]) -> Result<Vec<LinkPlan>, FrontendError> {
    let mut plans = vec![LinkPlan::default(); stages.len()];
    // Program-wide texture units and block bindings: explicit ones first, the rest in order.
    let mut units: HashMap<String, u32> = HashMap::new();
    let mut blocks: HashMap<String, u32> = HashMap::new();
    for stage in stages {
        for s in &stage.declarations.samplers {
            if let Some(unit) = s.unit {
                units.entry(s.name.clone()).or_insert(unit);
            }
        }
        for b in &stage.declarations.uniform_blocks {
            if let Some(binding) = b.binding {
                blocks.entry(b.name.clone()).or_insert(binding);
            }
        }
    }
    for stage in stages {
        for s in &stage.declarations.samplers {
            if !units.contains_key(&s.name) {
                let next = (0..).find(|u| !units.values().any(|v| v == u)).unwrap_or(0);
                units.insert(s.name.clone(), next);
            }
        }
        for b in &stage.declarations.uniform_blocks {
            if !blocks.contains_key(&b.name) {
                let next = (0..)
                    .find(|u| !blocks.values().any(|v| v == u))
                    .unwrap_or(0);
                blocks.insert(b.name.clone(), next);
            }
        }
    }
    let mut upstream: Option<(BTreeMap<String, u32>, &ParsedShader)> = None;
    let mut interpolation_overrides: Vec<(usize, String, Vec<&'static str>)> = Vec::new();
    for (index, stage) in stages.iter().enumerate() {
        let plan = &mut plans[index];
        plan.texture_units = units.clone();
        plan.block_bindings = blocks.clone();
        match &upstream {
            None if stage.stage == Stage::Vertex => {
                let offered = attribute_locations();
                for input in stage.declarations.varyings(Direction::In) {
                    if !offered.contains_key(&input.key) {
                        return Err(link_error(
                            &stage.file,
                            input.range.clone(),
                            format!("the scene offers no vertex attribute `{}`", input.key),
                            "the scenes offer `in vec3 position`, `in vec3 normal` and `in vec2 tex_coord`".into(),
                        ));
                    }
                }
                plan.input_locations = offered;
            }
            None => {}
            Some((locations, previous)) => {
                let outputs: HashMap<&str, &crate::frontend::declarations::Varying> = previous
                    .declarations
                    .varyings(Direction::Out)
                    .map(|v| (v.key.as_str(), v))
                    .collect();
                for input in stage.declarations.varyings(Direction::In) {
                    // Read nowhere but its declaration.
                    let unused = input.block.is_none()
                        && !crate::frontend::interfaces::is_read(
                            stage,
                            &[input.variable.as_str()],
                            &input.range,
                        );
                    if !outputs.contains_key(input.key.as_str()) && unused {
                        // GL links an input nothing reads, written or not.
                        plan.unlinked_inputs.insert(input.key.clone());
                        continue;
                    }
                    let Some(output) = outputs.get(input.key.as_str()) else {
                        if let Some(error) = member_of_named_block(previous, stage, input) {
                            return Err(error);
                        }
                        // In declaration order, so the message is the same every time.
                        let written: Vec<&str> = previous
                            .declarations
                            .varyings(Direction::Out)
                            .map(|v| v.key.as_str())
                            .collect();
                        return Err(link_error(
                            &stage.file,
                            input.range.clone(),
                            format!(
                                "the {} shader does not write `{}`",
                                previous.stage, input.key
                            ),
                            format!(
                                "GL links stages by name; the {} shader writes: {}",
                                previous.stage,
                                if written.is_empty() {
                                    "nothing".into()
                                } else {
                                    written.join(", ")
                                }
                            ),
                        ));
                    };
                    let smooth = |q: &[&'static str]| -> Vec<&'static str> {
                        q.iter().copied().filter(|w| *w != "smooth").collect()
                    };
                    if stage.stage == Stage::Fragment
                        && smooth(&output.interpolation) != smooth(&input.interpolation)
                    {
                        interpolation_overrides.push((
                            index - 1,
                            output.key.clone(),
                            input.interpolation.clone(),
                        ));
                    }
                    if output.type_text != input.type_text {
                        return Err(link_error(
                            &stage.file,
                            input.range.clone(),
                            format!(
                                "`{}` is a `{}` here, but the {} shader writes a `{}`",
                                input.key, input.type_text, previous.stage, output.type_text
                            ),
                            "the types of an output and the input of the same name must match"
                                .into(),
                        ));
                    }
                }
                plan.input_locations = locations.iter().map(|(k, v)| (k.clone(), *v)).collect();
            }
        }
        let outputs =
            assign_locations(stage.declarations.varyings(Direction::Out), &HashMap::new());
        upstream = Some((outputs, stage));
    }
    for (index, key, interpolation) in interpolation_overrides {
        plans[index].output_interpolation.insert(key, interpolation);
    }
    Ok(plans)
}

/// What one binding of group 0 holds.
#[derive(Clone, Debug)]
pub(crate) enum Slot {
    Uniform { stage: Stage, block: UniformBlock },
    Texture(Texture, Stage),
    Sampler(Texture, Stage),
}

/// A render program: vertex and fragment shaders linked, with their pipeline.
pub struct Program {
    pub label: String,
    pub shaders: Vec<CompiledShader>,
    pub pipeline: wgpu::RenderPipeline,
    /// Samples per pixel of the targets the pipeline draws into.
    pub samples: u32,
    layout: wgpu::BindGroupLayout,
    slots: BTreeMap<u32, Slot>,
    visibility: BTreeMap<u32, wgpu::ShaderStages>,
}

fn view_dimension(sampler_type: &str) -> wgpu::TextureViewDimension {
    let base = sampler_type
        .trim_start_matches(['i', 'u'])
        .trim_end_matches("Shadow");
    match base {
        "sampler1D" => wgpu::TextureViewDimension::D1,
        "sampler3D" => wgpu::TextureViewDimension::D3,
        "samplerCube" => wgpu::TextureViewDimension::Cube,
        "samplerCubeArray" => wgpu::TextureViewDimension::CubeArray,
        "sampler2DArray" | "sampler1DArray" => wgpu::TextureViewDimension::D2Array,
        _ => wgpu::TextureViewDimension::D2,
    }
}

fn sample_type(texture: &Texture) -> wgpu::TextureSampleType {
    if texture.comparison {
        wgpu::TextureSampleType::Depth
    } else if texture.sampler_type.starts_with('i') {
        wgpu::TextureSampleType::Sint
    } else if texture.sampler_type.starts_with('u') {
        wgpu::TextureSampleType::Uint
    } else {
        wgpu::TextureSampleType::Float { filterable: true }
    }
}

/// Creates a shader module from naga IR, turning wgpu's validation errors into values.
pub fn shader_module(
    gpu: &Gpu,
    label: &str,
    module: &naga::Module,
) -> Result<wgpu::ShaderModule, ProgramError> {
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Naga(Cow::Owned(module.clone())),
        });
    if let Some(error) = pollster::block_on(scope.pop()) {
        return Err(ProgramError::Device {
            what: format!("shader module {label}"),
            message: error.to_string(),
        });
    }
    Ok(module)
}

/// The render pipeline every draw of the grader uses: triangle lists without culling (the
/// cube faces' y flip reverses the winding, and with depth testing on closed meshes culling
/// changes nothing visible), a depth test, and one float colour target per fragment output.
pub(crate) fn render_pipeline(
    gpu: &Gpu,
    label: &str,
    layout: &wgpu::PipelineLayout,
    vertex: &wgpu::ShaderModule,
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    fragment: &CompiledShader,
    samples: u32,
) -> Result<wgpu::RenderPipeline, ProgramError> {
    let fragment_module = shader_module(gpu, &format!("{label} fragment"), &fragment.module)?;
    // Every framebuffer the lab draws into has one colour attachment, location 0: GL
    // drops what a fragment shader writes to other locations, and so does the pipeline.
    let targets = [Some(wgpu::ColorTargetState {
        format: COLOR_FORMAT,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    })];
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let pipeline = gpu
        .device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: vertex,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                buffers,
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: wgpu::MultisampleState {
                count: samples,
                ..Default::default()
            },
            fragment: Some(wgpu::FragmentState {
                module: &fragment_module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
    if let Some(error) = pollster::block_on(scope.pop()) {
        return Err(ProgramError::Device {
            what: format!("pipeline {label}"),
            message: error.to_string(),
        });
    }
    Ok(pipeline)
}

/// Collects the bindings of group 0 over all stages; the same binding in two stages must
/// hold the same thing.
pub(crate) fn collect_slots(
    reflections: &[(&Reflection, wgpu::ShaderStages)],
) -> (BTreeMap<u32, Slot>, BTreeMap<u32, wgpu::ShaderStages>) {
    let mut slots = BTreeMap::new();
    let mut stages: BTreeMap<u32, wgpu::ShaderStages> = BTreeMap::new();
    for &(reflection, stage_visibility) in reflections {
        for block in &reflection.uniform_blocks {
            slots.entry(block.binding).or_insert_with(|| Slot::Uniform {
                stage: reflection.stage,
                block: block.clone(),
            });
            *stages
                .entry(block.binding)
                .or_insert(wgpu::ShaderStages::NONE) |= stage_visibility;
        }
        for texture in &reflection.textures {
            slots
                .entry(texture.texture_binding)
                .or_insert_with(|| Slot::Texture(texture.clone(), reflection.stage));
            slots
                .entry(texture.sampler_binding)
                .or_insert_with(|| Slot::Sampler(texture.clone(), reflection.stage));
            for binding in [texture.texture_binding, texture.sampler_binding] {
                *stages.entry(binding).or_insert(wgpu::ShaderStages::NONE) |= stage_visibility;
            }
        }
    }
    (slots, stages)
}

/// The bind group layout of group 0 for the given slots.
pub(crate) fn layout_for(
    gpu: &Gpu,
    label: &str,
    slots: &BTreeMap<u32, Slot>,
    stages: &BTreeMap<u32, wgpu::ShaderStages>,
) -> wgpu::BindGroupLayout {
    let entries: Vec<wgpu::BindGroupLayoutEntry> = slots
        .iter()
        .map(|(&binding, slot)| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: stages[&binding],
            ty: match slot {
                Slot::Uniform { .. } => wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                Slot::Texture(texture, _) => wgpu::BindingType::Texture {
                    sample_type: sample_type(texture),
                    view_dimension: view_dimension(&texture.sampler_type),
                    multisampled: false,
                },
                Slot::Sampler(texture, _) => wgpu::BindingType::Sampler(if texture.comparison {
                    wgpu::SamplerBindingType::Comparison
                } else {
                    wgpu::SamplerBindingType::Filtering
                }),
            },
            count: None,
        })
        .collect();
    gpu.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        })
}

impl Program {
    /// Links and compiles a vertex and a fragment shader into a render pipeline.
    pub fn new(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        fragment: &ParsedShader,
    ) -> Result<Program, ProgramError> {
        Program::multisampled(gpu, label, vertex, fragment, 1)
    }

    /// [`Program::new`] for targets with `samples` samples per pixel.
    pub fn multisampled(
        gpu: &Gpu,
        label: &str,
        vertex: &ParsedShader,
        fragment: &ParsedShader,
        samples: u32,
    ) -> Result<Program, ProgramError> {
        let plans = link(&[vertex, fragment])?;
        let vertex = vertex.compile(&plans[0], &StageForm::Native)?;
        let fragment = fragment.compile(&plans[1], &StageForm::Native)?;
        let (slots, stages) = collect_slots(&[
            (&vertex.reflection, wgpu::ShaderStages::VERTEX),
            (&fragment.reflection, wgpu::ShaderStages::FRAGMENT),
        ]);
        let layout = layout_for(gpu, label, &slots, &stages);
        let pipeline_layout = gpu
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(label),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let vertex_module = shader_module(gpu, &format!("{label} vertex"), &vertex.module)?;
        let attributes: Vec<wgpu::VertexAttribute> = vertex
            .reflection
            .inputs
            .iter()
            .filter_map(|input| {
                let (_, offset, format) =
                    ATTRIBUTES.iter().find(|(name, ..)| *name == input.key)?;
                Some(wgpu::VertexAttribute {
                    format: *format,
                    offset: *offset,
                    shader_location: input.location?,
                })
            })
            .collect();
        let pipeline = render_pipeline(
            gpu,
            label,
            &pipeline_layout,
            &vertex_module,
            &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<super::mesh::Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
            &fragment,
            samples,
        )?;
        Ok(Program {
            label: label.to_owned(),
            shaders: vec![vertex, fragment],
            pipeline,
            samples,
            layout,
            slots,
            visibility: stages,
        })
    }

    /// Builds the bind group of one draw: uniform buffers filled by name from `values`,
    /// textures by name from `textures`.
    pub fn bind_group(
        &self,
        gpu: &Gpu,
        values: &Values,
        textures: &HashMap<&str, BoundTexture<'_>>,
    ) -> Result<wgpu::BindGroup, BindError> {
        bind_group(
            gpu,
            &self.label,
            &self.layout,
            &self.slots,
            values,
            textures,
        )
    }

    pub fn stage_visibility(&self) -> &BTreeMap<u32, wgpu::ShaderStages> {
        &self.visibility
    }
}

pub(crate) fn bind_group(
    gpu: &Gpu,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    slots: &BTreeMap<u32, Slot>,
    values: &Values,
    textures: &HashMap<&str, BoundTexture<'_>>,
) -> Result<wgpu::BindGroup, BindError> {
    let mut buffers = Vec::new();
    for (binding, slot) in slots {
        if let Slot::Uniform { stage, block } = slot {
            let data = fill_block(*stage, block, values)?;
            let buffer = gpu
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&block.name),
                    contents: &data,
                    usage: wgpu::BufferUsages::UNIFORM,
                });
            buffers.push((*binding, buffer));
        }
    }
    let offered_textures = || {
        textures
            .keys()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut entries = Vec::new();
    for (binding, slot) in slots {
        let resource = match slot {
            Slot::Uniform { .. } => {
                let buffer = &buffers
                    .iter()
                    .find(|(b, _)| b == binding)
                    .expect("filled above")
                    .1;
                buffer.as_entire_binding()
            }
            Slot::Texture(texture, stage) | Slot::Sampler(texture, stage) => {
                let bound = textures.get(texture.name.as_str()).ok_or_else(|| {
                    BindError::MissingTexture {
                        stage: *stage,
                        name: texture.name.clone(),
                        offered: offered_textures(),
                    }
                })?;
                match slot {
                    Slot::Texture(..) => wgpu::BindingResource::TextureView(bound.view),
                    _ => wgpu::BindingResource::Sampler(bound.sampler),
                }
            }
        };
        entries.push(wgpu::BindGroupEntry {
            binding: *binding,
            resource,
        });
    }
    Ok(gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    }))
}

/// Lays the values out as std140 at the offsets naga computed.
fn fill_block(stage: Stage, block: &UniformBlock, values: &Values) -> Result<Vec<u8>, BindError> {
    let mut data = vec![0u8; block.size.max(16) as usize];
    let offered = || {
        values
            .0
            .keys()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for member in &block.members {
        let value = values
            .0
            .get(&member.name)
            .ok_or_else(|| BindError::MissingUniform {
                stage,
                name: member.name.clone(),
                offered: offered(),
            })?;
        let at = member.offset as usize;
        let mut put = |bytes: &[u8], offset: usize| {
            let end = (at + offset + bytes.len()).min(data.len());
            let start = (at + offset).min(end);
            data[start..end].copy_from_slice(&bytes[..end - start]);
        };
        let wrong = |provided: &str| BindError::WrongType {
            stage,
            name: member.name.clone(),
            declared: if member.from_bool {
                "bool".into()
            } else {
                member.ty.clone()
            },
            provided: provided.into(),
        };
        match (member.ty.as_str(), value) {
            ("float", Value::Float(v)) => put(&v.to_le_bytes(), 0),
            ("int", Value::Int(v)) => put(&v.to_le_bytes(), 0),
            ("uint", Value::Bool(v)) if member.from_bool => put(&u32::from(*v).to_le_bytes(), 0),
            ("uint", Value::Int(v)) => put(&(*v as u32).to_le_bytes(), 0),
            ("vec3", Value::Vec3(v)) => put(bytemuck::cast_slice(&v.to_array()), 0),
            ("vec4", Value::Vec4(v)) => put(bytemuck::cast_slice(&v.to_array()), 0),
            ("mat4", Value::Mat4(m)) => put(bytemuck::cast_slice(&m.to_cols_array()), 0),
            ("mat3", Value::Mat4(m)) => {
                // std140 pads each mat3 column to 16 bytes.
                for (i, column) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
                    put(bytemuck::cast_slice(&column.truncate().to_array()), i * 16);
                }
            }
            (ty, Value::Mat4Array(ms)) if ty.starts_with("mat4[") => {
                for (i, m) in ms.iter().enumerate() {
                    put(bytemuck::cast_slice(&m.to_cols_array()), i * 64);
                }
            }
            (_, Value::Float(_)) => return Err(wrong("float")),
            (_, Value::Int(_)) => return Err(wrong("int")),
            (_, Value::Bool(_)) => return Err(wrong("bool")),
            (_, Value::Vec3(_)) => return Err(wrong("vec3")),
            (_, Value::Vec4(_)) => return Err(wrong("vec4")),
            (_, Value::Mat4(_)) => return Err(wrong("mat4")),
            (_, Value::Mat4Array(ms)) => return Err(wrong(&format!("mat4[{}]", ms.len()))),
        }
    }
    Ok(data)
}
