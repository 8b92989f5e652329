//! The generated halves of the emulated stages: what is spliced around the student's
//! vertex or geometry shader so that it runs as a compute shader, and the generated shaders
//! the emulation adds (primitive assembly without a geometry stage, and the pass-through
//! vertex shader that rasterises the emitted triangles into one cube face).
//!
//! Generated resources live in bind group 1; group 0 stays the student's, exactly as in
//! the native stages.

use crate::frontend::declarations::{Declarations, Direction};
use crate::frontend::geometry::GeometryLayout;
use crate::frontend::reflect::StageVarying;

use super::bindings::{self, AssemblyInput};
use super::record::{Field, Record, POSITION_OFFSET};

pub const WORKGROUP: u32 = 64;

/// A marker in a triangle slot that no triangle was emitted there.
pub const UNUSED: u32 = u32::MAX;

/// A flag on a triangle slot's third vertex index: the triangle lies wholly outside one
/// plane of the clip volume, so it cannot cover a pixel and the compaction leaves it out of
/// its face's draw. The test is linear in homogeneous coordinates (all three corners beyond
/// the same plane), exactly the rasteriser's trivial reject, so the image cannot change; a
/// NaN corner fails every comparison and keeps its triangle. The emitted triangles (and
/// the report on them) are unchanged.
pub const CULLED: u32 = 1 << 31;

/// GLSL of `_sg_outcode(p)`: one bit per plane of WebGPU's clip volume that `p` is beyond.
pub const OUTCODE: &str = "uint _sg_outcode(vec4 p) { uint c = 0u; \
    if (p.x > p.w) { c = c | 1u; } if (p.x < -p.w) { c = c | 2u; } \
    if (p.y > p.w) { c = c | 4u; } if (p.y < -p.w) { c = c | 8u; } \
    if (p.z > p.w) { c = c | 16u; } if (p.z < 0.0) { c = c | 32u; } return c; }";

/// GLSL of a vertex's code word for primitive assembly: its out-code in the low six bits,
/// and above them its layer, clamped to 7 (so 6 and 7 both stand for a layer outside 0..5,
/// negative ones included, whose triangles no face draws). Plain primitive assembly reads three of these words per triangle instead of
/// three positions and a layer (three words instead of thirteen): on a CPU driver every
/// word a lane loads costs a scalar load and a bounds check.
pub fn vertex_code(position: &str, layer: &str) -> String {
    format!("(_sg_outcode({position}) | (min(uint({layer}), 7u) << 6u))")
}

/// Where each attribute the scenes offer sits in a vertex of the mesh, in floats.
pub const ATTRIBUTE_WORDS: [(&str, u32, u32); 3] =
    [("position", 0, 3), ("normal", 3, 3), ("tex_coord", 6, 2)];
pub const VERTEX_WORDS: u32 = 8;

/// GLSL of a stage's outputs (its `gl_Position` and the user outputs the record keeps) as
/// the record's `vec4`s, for wide stores.
fn output_vec4s(declarations: &Declarations, record: &Record) -> Vec<String> {
    record.vec4_values("_sg_gl_Position", |key| {
        declarations
            .varyings(Direction::Out)
            .find(|output| output.key == key)
            .map(|output| output.variable.clone())
    })
}

/// Whether the vertex stage writes [code words](vertex_code) for primitive assembly (only
/// when no geometry stage follows), and how.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexCodes {
    /// A geometry stage follows.
    None,
    /// One invocation per (instance, vertex), and one word each, at `instance *
    /// vertex_count + vertex`.
    PerInstance,
    /// The codes of every instance (at most [`PACKED_INSTANCES`]), which one invocation
    /// runs in turn, packed into one `uvec2` per vertex, nine bits per instance, three
    /// instances per word: primitive assembly then classifies a triangle for every
    /// instance with three loads, where it took three per instance.
    Packed,
}

/// Instances whose code words fit one [`VertexCodes::Packed`] `uvec2`.
pub const PACKED_INSTANCES: u32 = 6;

/// The vertex shader as compute: one invocation per (instance, vertex), or with `fused` one
/// per vertex for all instances in turn (the mesh's vertex loaded once; only for shaders with
/// no global variables of their own, which GL gives each invocation fresh), attributes
/// pulled from the mesh, outputs stored as a [`Record`] at `instance * vertex_count +
/// vertex`, and code words as `codes` says ([`VertexCodes::Packed`] only when fused).
///
/// A vertex's layer is its `gl_Layer`, or with `layer_from` the output of that name (the
/// flat input a [pass-through](crate::frontend::passthrough) geometry shader copies).
pub fn vertex_stage(
    declarations: &Declarations,
    record: &Record,
    codes: VertexCodes,
    fused: bool,
    layer_from: Option<&str>,
) -> (String, String) {
    assert!(
        fused || codes != VertexCodes::Packed,
        "packed codes are written by one thread for all instances"
    );
    let layer = layer_from.unwrap_or("_sg_gl_Layer");
    let code = vertex_code("_sg_gl_Position", layer);
    // With codes, each vertex's layer as written also goes to a buffer of its own, for an
    // inspected update's assembly and report.
    let layer_store = format!("    _sg_vs_layers[_sg_id] = uint({layer});\n");
    let (outcode, code_store) = match codes {
        VertexCodes::None => ("", String::new()),
        VertexCodes::PerInstance => (
            OUTCODE,
            format!("    _sg_vs_codes[_sg_id] = {code};\n{layer_store}"),
        ),
        VertexCodes::Packed => (
            OUTCODE,
            format!(
                "    uint _sg_code = {code} << (9u * (_sg_i % 3u));
    if (_sg_i < 3u) {{ _sg_packed.x |= _sg_code; }} else {{ _sg_packed.y |= _sg_code; }}
{layer_store}"
            ),
        ),
    };
    let bindings = bindings::declarations(bindings::vertex_slots(codes).numbered(), " ");
    let prelude = format!(
        "layout(local_size_x = {WORKGROUP}) in; {bindings}{outcode}{}",
        if outcode.is_empty() { "" } else { " " }
    );
    let mut loads = String::new();
    for input in declarations.varyings(Direction::In) {
        if let Some((_, offset, words)) =
            ATTRIBUTE_WORDS.iter().find(|(name, ..)| *name == input.key)
        {
            let swizzle = ["x", "y", "z", "w"];
            let components: Vec<String> = (0..*words)
                .map(|i| {
                    let word = offset + i;
                    format!(
                        "_sg_vertex_words[{}].{}",
                        word / 4,
                        swizzle[(word % 4) as usize]
                    )
                })
                .collect();
            loads.push_str(&format!(
                "    {} = vec{words}({});\n",
                input.variable,
                components.join(", ")
            ));
        }
    }
    // Whole vec4s: one wide store (and one bounds check) per four words.
    let stores: String = output_vec4s(declarations, record)
        .iter()
        .enumerate()
        .map(|(k, value)| format!("    _sg_vs_out[_sg_dst + {k}u] = {value};\n"))
        .collect();
    let load_vertex = format!(
        "    // Whole vec4s: a CPU driver loads lane by lane, once per access, whatever its width.
    uint _sg_src = _sg_vertex_index * {vertex_vec4s}u;
    vec4 _sg_vertex_words[{vertex_vec4s}];
    for (uint _sg_j = 0u; _sg_j < {vertex_vec4s}u; _sg_j++) {{ _sg_vertex_words[_sg_j] = _sg_mesh[_sg_src + _sg_j]; }}
{loads}",
        vertex_vec4s = VERTEX_WORDS / 4,
    );
    let stride4 = record.stride / 4;
    let (packed_start, packed_end) = if codes == VertexCodes::Packed {
        (
            "    uvec2 _sg_packed = uvec2(0u);\n",
            "    _sg_vs_codes[_sg_vertex_index] = _sg_packed;\n",
        )
    } else {
        ("", "")
    };
    let epilogue = if fused {
        format!(
            "void main() {{
    _sg_vertex_index = gl_GlobalInvocationID.x + _sg_first;
    if (_sg_vertex_index >= _sg_vertex_count) {{ return; }}
{load_vertex}{packed_start}    // The instances in turn, each with the built-ins GL starts an invocation with (the
    // student's outputs are undefined until written, as in GL).
    for (uint _sg_i = 0u; _sg_i < _sg_instance_count; _sg_i++) {{
    _sg_instance_index = _sg_instance_base + _sg_i;
    _sg_gl_Position = vec4(0.0); _sg_gl_Layer = 0;
    _sg_student_main();
    uint _sg_id = _sg_i * _sg_vertex_count + _sg_vertex_index;
    uint _sg_dst = _sg_id * {stride4}u;
{stores}{code_store}    }}
{packed_end}}}
"
        )
    } else {
        format!(
            "void main() {{
    // x is the vertex and y the instance (of this dispatch's group of instances), so no
    // lane divides to find them.
    _sg_vertex_index = gl_GlobalInvocationID.x + _sg_first;
    if (_sg_vertex_index >= _sg_vertex_count) {{ return; }}
    uint _sg_id = gl_GlobalInvocationID.y * _sg_vertex_count + _sg_vertex_index;
    _sg_instance_index = _sg_instance_base + gl_GlobalInvocationID.y;
{load_vertex}    _sg_student_main();
    uint _sg_dst = _sg_id * {stride4}u;
{stores}{code_store}}}
"
        )
    };
    (prelude, epilogue)
}

/// The geometry shader as compute: one invocation per (instance, input primitive, GS
/// invocation). `EmitVertex()` keeps the outputs of the strip's last three vertices in
/// registers and, once the strip has three, stores the triangle into its group of triangle
/// slots (an invocation's when inspected; a plain update's thread's, which with `fused`
/// holds every invocation of its primitive), so GL's order (by primitive, then invocation,
/// then emission) is the slot order and no atomics are needed. A plain update stores only
/// the triangles that can cover a pixel, and with them the vertices they use, and gives
/// each group its count and [packed per-layer counts](packed_layer_count); the `inspect`
/// variant (an inspected update) stores every vertex, its layer and every triangle, the
/// others flagged [`CULLED`], and each invocation's counts for the report.
pub fn geometry_stage(
    declarations: &Declarations,
    layout: &GeometryLayout,
    upstream: &Record,
    record: &Record,
    (inspect, fused, single_layer): (bool, bool, bool),
) -> (String, String) {
    // Where the framebuffer is not layered, GL ignores the layer written.
    let layer = if single_layer {
        "0u"
    } else {
        "uint(_sg_gl_Layer)"
    };
    let prelude = geometry_prelude(declarations, layout, record, (inspect, layer));
    let epilogue = geometry_epilogue(declarations, layout, upstream, fused);
    (prelude, epilogue)
}

/// GLSL snippets of the registers that hold a strip's last three vertex records, one
/// `vec4` per record word, split out so that [`geometry_emit`] reads as the `EmitVertex()`
/// it generates.
struct StripRegisters {
    /// The declarations of the three records (`_sg_r0_*`, `_sg_r1_*`, `_sg_r2_*`).
    declarations: String,
    /// `_sg_store`'s parameters after the vertex index.
    params: String,
    /// `_sg_store`'s body: each word to its place in the vertex records.
    store_body: String,
    /// The arguments that pass r0, r1 and r2 to `_sg_store`.
    args: [String; 3],
    /// The stage's outputs into r0.
    fill: String,
    /// r1 into r2 and r0 into r1, once a vertex is emitted.
    shift: String,
}

/// The [registers](StripRegisters) of a geometry stage whose outputs `record` keeps.
fn strip_registers(declarations: &Declarations, record: &Record) -> StripRegisters {
    let words = output_vec4s(declarations, record);
    let wide = words.len();
    // The record of the vertex just emitted (r0) and of the two before it in the strip (r1,
    // r2), kept in registers so that a vertex is written only once a triangle that can
    // cover a pixel uses it: most of what a layered shader emits lands outside its face.
    let ring = |name: &str| -> String {
        (0..wide)
            .map(|k| format!("vec4 _sg_{name}_{k}; "))
            .collect()
    };
    let params: String = (0..wide)
        .map(|k| format!("vec4 w{k}"))
        .collect::<Vec<_>>()
        .join(", ");
    let store_body: String = (0..wide)
        .map(|k| format!("_sg_gs_vertices[vertex * {wide}u + {k}u] = w{k}; "))
        .collect();
    let args = |name: &str| -> String {
        (0..wide)
            .map(|k| format!("_sg_{name}_{k}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let fill: String = words
        .iter()
        .enumerate()
        .map(|(k, value)| format!("_sg_r0_{k} = {value}; "))
        .collect();
    let shift: String = (0..wide)
        .map(|k| format!("_sg_r2_{k} = _sg_r1_{k}; _sg_r1_{k} = _sg_r0_{k}; "))
        .collect();
    StripRegisters {
        declarations: format!("{}{}{}", ring("r0"), ring("r1"), ring("r2")),
        params,
        store_body,
        args: [args("r0"), args("r1"), args("r2")],
        fill,
        shift,
    }
}

/// The geometry stage's prelude: its bindings and globals, then the functions that stand
/// in for `EmitVertex()` and `EndPrimitive()` (from [`geometry_emit`]).
fn geometry_prelude(
    declarations: &Declarations,
    layout: &GeometryLayout,
    record: &Record,
    (inspect, layer): (bool, &str),
) -> String {
    let registers = strip_registers(declarations, record);
    // An inspected update keeps every emitted vertex's layer, for the report.
    let layer_store = if inspect {
        format!("_sg_gs_layers[_sg_vertex] = {layer};")
    } else {
        String::new()
    };
    let bindings = bindings::declarations(bindings::geometry_slots(inspect).numbered(), " ");
    let globals = format!(
        "layout(local_size_x = {WORKGROUP}) in; {bindings}\
         const uint _sg_write_all = {write_all}u; \
         uint _sg_slot = 0u; uint _sg_column = 0u; uint _sg_rows = 0u; uint _sg_emitted = 0u; uint _sg_dropped = 0u; uint _sg_strip = 0u; uint _sg_triangles = 0u; uint _sg_stored = 0u; uint _sg_tri_base = 0u; uvec3 _sg_layer_counts = uvec3(0u); \
         uint _sg_outside1 = 0u; uint _sg_outside2 = 0u; \
         bool _sg_written1 = false; bool _sg_written2 = false; \
         {ring} \
         {OUTCODE} ",
        ring = registers.declarations,
        write_all = u32::from(inspect),
    );
    globals + &geometry_emit(layout, &registers, (&layer_store, layer))
}

/// GLSL of `_sg_store`, `_sg_EmitVertex()` and `_sg_EndPrimitive()`: what the student's
/// `EmitVertex()` and `EndPrimitive()` call, with the strip kept in `registers` and
/// `layer_store` (empty unless inspected) keeping each vertex's layer.
fn geometry_emit(
    layout: &GeometryLayout,
    registers: &StripRegisters,
    (layer_store, layer): (&str, &str),
) -> String {
    let StripRegisters {
        params,
        store_body,
        args: [a0, a1, a2],
        fill,
        shift,
        ..
    } = registers;
    let max_vertices = layout.max_vertices;
    let max_triangles = layout.max_triangles();
    format!(
        "void _sg_store(uint vertex, {params}) {{ {store_body}}} \
         void _sg_EmitVertex() {{ \
           if (_sg_emitted >= {max_vertices}u) {{ _sg_dropped += 1u; return; }} \
           uint _sg_vertex = _sg_emitted * _sg_rows + _sg_column; \
           {fill} \
           bool _sg_written0 = _sg_write_all != 0u; \
           if (_sg_written0) {{ _sg_store(_sg_vertex, {a0}); }} \
           {layer_store} \
           uint _sg_outside = _sg_outcode(_sg_gl_Position); \
           _sg_emitted += 1u; _sg_strip += 1u; \
           if (_sg_strip >= 3u && _sg_triangles < {max_triangles}u) {{ \
             uint _sg_a = _sg_vertex - 2u * _sg_rows; uint _sg_b = _sg_vertex - _sg_rows; \
             if (((_sg_strip - 3u) & 1u) == 1u) {{ _sg_a = _sg_vertex - _sg_rows; _sg_b = _sg_vertex - 2u * _sg_rows; }} \
             bool _sg_culled = (_sg_outside & _sg_outside1 & _sg_outside2) != 0u; \
             if (_sg_culled) {{ _sg_b = _sg_b | {CULLED}u; }} else {{ \
               if (!_sg_written0) {{ _sg_store(_sg_vertex, {a0}); _sg_written0 = true; }} \
               if (!_sg_written1) {{ _sg_store(_sg_vertex - _sg_rows, {a1}); _sg_written1 = true; }} \
               if (!_sg_written2) {{ _sg_store(_sg_vertex - 2u * _sg_rows, {a2}); _sg_written2 = true; }} \
             }} \
             if (!_sg_culled || _sg_write_all != 0u) {{ \
               _sg_gs_triangles[_sg_tri_base + _sg_stored] = uvec4(_sg_vertex, _sg_a, _sg_b, {layer}); \
               _sg_stored += 1u; \
               if (_sg_write_all == 0u) {{ _sg_layer_counts += {count_layer}; }} \
             }} \
             _sg_triangles += 1u; \
           }} \
           {shift} \
           _sg_written2 = _sg_written1; _sg_written1 = _sg_written0; \
           _sg_outside2 = _sg_outside1; _sg_outside1 = _sg_outside; \
         }} \
         void _sg_EndPrimitive() {{ _sg_strip = 0u; }} ",
        count_layer = packed_layer_count(layer),
    )
}

/// GLSL that copies each input the student's geometry shader declares from the upstream
/// record's words (`_sg_in_words`) into its array, at corner `_sg_k`: an array, a matrix
/// or a struct part by part (element, column or member), into the same place of the
/// input's element of the same type.
fn geometry_input_loads(declarations: &Declarations, upstream: &Record) -> String {
    let mut loads = String::new();
    for input in declarations.varyings(Direction::In) {
        if let Some(field) = upstream.field(&input.key) {
            for part in &field.parts {
                loads.push_str(&format!(
                    "        {}[_sg_k]{} = {};\n",
                    input.variable,
                    part.path,
                    part.load_vec4("_sg_in_words", "0u")
                ));
            }
        }
    }
    loads
}

/// The geometry stage's `main`: a thread loads its primitive's inputs, then runs its GS
/// invocation (or with `fused`, every invocation of its primitive) and stores the counts.
fn geometry_epilogue(
    declarations: &Declarations,
    layout: &GeometryLayout,
    upstream: &Record,
    fused: bool,
) -> String {
    let invocations = layout.invocations;
    let max_triangles = layout.max_triangles();
    let corners = layout.input.vertex_count();
    let loads = geometry_input_loads(declarations, upstream);
    // With `fused`, one thread runs every GS invocation of its primitive in turn, so the
    // inputs are loaded once, not once per invocation. The loop's bound is a uniform, so
    // that no tuning unrolls it: unrolled, the student's `main` would be inlined once per
    // invocation, and compiling that cost more than it saved. Only shaders whose
    // invocations share nothing but their inputs may run so: the caller fuses none with a
    // global variable of its own, since GL gives each invocation fresh globals and one
    // thread would carry them over.
    //
    // A plain update stores a thread's triangles in one group of slots with one count, so
    // the compaction, whose cost is mostly per group, walks a group per primitive rather
    // than per invocation. (Threads of several primitives each were tried: the geometry
    // stage ran slower inside the loop around them by more than the compaction saved.)
    let group_slots = if fused { invocations } else { 1 } * max_triangles;
    // The invocations a thread runs: a loop over them all, or a block around its one.
    let (first_id, (loop_head, one_invocation), id) = if fused {
        (
            format!("_sg_first + _sg_thread * {invocations}u"),
            (
                "for (uint _sg_invocation = 0u; _sg_invocation < _sg_invocations; _sg_invocation++) ",
                String::new(),
            ),
            "_sg_first_id + _sg_invocation",
        )
    } else {
        (
            "_sg_first + _sg_thread".to_owned(),
            (
                "",
                format!(" uint _sg_invocation = _sg_first_id % {invocations}u;"),
            ),
            "_sg_first_id",
        )
    };
    format!(
        "void main() {{
    uint _sg_thread = gl_GlobalInvocationID.x;
    uint _sg_group_stored = 0u;
    // The first invocation this thread runs (its only one without fusing).
    uint _sg_first_id = {first_id};
    if (_sg_first_id >= _sg_total) {{ return; }}
    uint _sg_primitive_global = _sg_first_id / {invocations}u;
    uint _sg_instance = _sg_primitive_global / _sg_primitive_count;
    uint _sg_primitive = _sg_primitive_global % _sg_primitive_count;
    for (uint _sg_k = 0u; _sg_k < {corners}u; _sg_k++) {{
        uint _sg_in_vertex = _sg_instance * _sg_vertex_count + _sg_indices[_sg_primitive * {corners}u + _sg_k];
        uint _sg_in_base = _sg_in_vertex * {upstream_stride4}u;
        // Whole vec4s, each loaded once (those no input reads are left out by the driver).
        vec4 _sg_in_words[{upstream_stride4}];
        for (uint _sg_j = 0u; _sg_j < {upstream_stride4}u; _sg_j++) {{ _sg_in_words[_sg_j] = _sg_vs_out[_sg_in_base + _sg_j]; }}
        _sg_gl_in_Position[_sg_k] = _sg_in_words[{position4}u];
{loads}    }}
    _sg_gl_PrimitiveIDIn = int(_sg_primitive);
    _sg_rows = _sg_total - _sg_first;
    {loop_head}{{{one_invocation}
        uint _sg_id = {id};
        _sg_slot = _sg_id - _sg_first;
        // Vertex records are stored emission-major: the k-th vertex of every invocation of
        // this dispatch in one run, each run ordered by GS invocation, then primitive. A
        // face's vertices then lie in a few sequential runs (whatever method sends them
        // there), which the rasteriser's vertex fetch streams, where slot-major records
        // would put a face's few vertices in every invocation's block and miss the cache
        // on nearly every one.
        _sg_column = _sg_invocation * (_sg_rows / {invocations}u) + _sg_slot / {invocations}u;
        _sg_gl_InvocationID = int(_sg_invocation);
        _sg_emitted = 0u; _sg_dropped = 0u; _sg_strip = 0u; _sg_triangles = 0u; _sg_stored = 0u;
        _sg_gl_Layer = 0; _sg_gl_Position = vec4(0.0);
        // An inspected update keeps a group of slots and the counts per invocation, for
        // the report; a plain one a group per thread.
        _sg_tri_base = _sg_write_all != 0u ? _sg_slot * {max_triangles}u : _sg_thread * {group_slots}u + _sg_group_stored;
        _sg_student_main();
        if (_sg_write_all != 0u) {{
            _sg_gs_counts[_sg_slot] = uvec4(_sg_emitted, _sg_dropped, _sg_triangles, _sg_stored);
        }}
        _sg_group_stored += _sg_stored;
    }}
    // The compaction reads how many triangles each group holds, in all and per layer.
    if (_sg_write_all == 0u) {{
        _sg_gs_counts[_sg_thread] = uvec4(_sg_layer_counts, _sg_group_stored);
    }}
}}
",
        invocations = layout.invocations,
        upstream_stride4 = upstream.stride / 4,
        position4 = POSITION_OFFSET / 4,
    )
}

/// Primitives each thread of primitive assembly walks: its triangles that can cover a pixel
/// go to its group of slots, in order, and its count says how many, so the compaction reads
/// only those (most of an instanced draw lands outside each instance's face).
pub const ASSEMBLY_RANGE: u32 = 16;

/// Primitive assembly without a geometry stage (the vertex shader wrote `gl_Layer`): one
/// triangle per (instance, triangle), the provoking (last) vertex first so that flat values
/// and the layer come from it, as in GL. A plain update reads the vertices' [code
/// words](vertex_code) and keeps only the triangles not wholly outside the clip volume; an
/// inspected one reads the records themselves and keeps every triangle, flagged, with its
/// layer as written. `input` says which, or a plain update from [packed](VertexCodes::Packed)
/// code words (see [`packed_assembly_shader`]); the stage's bindings are `input`'s.
pub(super) fn assembly_shader(record: &Record, input: AssemblyInput) -> String {
    let inspect = match input {
        AssemblyInput::PackedCodes => return packed_assembly_shader(),
        AssemblyInput::Records => true,
        AssemblyInput::Codes => false,
    };
    let classify = if inspect {
        format!(
            "uint layer = _sg_vs_layers[c];
        vec4 pa = _sg_vs_out[a * {stride4}u + {position4}u];
        vec4 pb = _sg_vs_out[b * {stride4}u + {position4}u];
        vec4 pc = _sg_vs_out[c * {stride4}u + {position4}u];
        bool culled = (_sg_outcode(pa) & _sg_outcode(pb) & _sg_outcode(pc)) != 0u;",
            stride4 = record.stride / 4,
            position4 = POSITION_OFFSET / 4,
        )
    } else {
        "uint code = _sg_vs_codes[c];
        uint layer = code >> 6u;
        bool culled = (_sg_vs_codes[a] & _sg_vs_codes[b] & code & 63u) != 0u;"
            .to_owned()
    };
    let bindings = bindings::declarations(bindings::assembly_slots(input).numbered(), "\n");
    format!(
        "#version 450 core
layout(local_size_x = {WORKGROUP}) in;
{bindings}const uint _sg_write_all = {write_all}u;
{OUTCODE}
void main() {{
    uint t = gl_GlobalInvocationID.x;
    uint begin = _sg_first + t * {ASSEMBLY_RANGE}u;
    if (begin >= _sg_total) {{ return; }}
    uint end = min(begin + {ASSEMBLY_RANGE}u, _sg_total);
    uint stored = 0u;
    uvec3 layer_counts = uvec3(0u);
    for (uint id = begin; id < end; id++) {{
        uint instance = id / _sg_primitive_count;
        uint primitive = id % _sg_primitive_count;
        uint base = instance * _sg_vertex_count;
        uint a = base + _sg_indices[primitive * 3u];
        uint b = base + _sg_indices[primitive * 3u + 1u];
        uint c = base + _sg_indices[primitive * 3u + 2u];
        {classify}
        if (!culled || _sg_write_all != 0u) {{
            _sg_triangles[t * {ASSEMBLY_RANGE}u + stored] = uvec4(c, a, culled ? b | {CULLED}u : b, layer);
            stored += 1u;
            layer_counts += {count_layer};
        }}
    }}
    _sg_group_counts[t] = _sg_write_all != 0u ? uvec4(0u, 0u, end - begin, stored) : uvec4(layer_counts, stored);
}}
",
        write_all = u32::from(inspect),
        count_layer = packed_layer_count("layer"),
    )
}

/// Plain primitive assembly from [packed](VertexCodes::Packed) code words: one thread per
/// range of primitives classifies each of them for every instance (the instances written
/// out, so that their counters stay in registers), and fills one group of slots per
/// (instance, range), numbered instance by instance so that GL's order is the groups'.
/// The mesh's indices and the vertices' codes are loaded once for all instances. It covers
/// the whole draw in one dispatch; a draw split into chunks is assembled from the records.
fn packed_assembly_shader() -> String {
    // Each instance written out with its constant component and shift, so that its
    // counters are registers rather than an array indexed per lane.
    let instances: String = (0..PACKED_INSTANCES)
        .map(|i| {
            let word = ["x", "y"][(i / 3) as usize];
            let shift = 9 * (i % 3);
            let code = |w: &str| format!("(w{w}.{word} >> {shift}u) & 511u");
            format!(
                "        if ({i}u < _sg_instance_count) {{
            uint ca = {ca}; uint cb = {cb}; uint cc = {cc};
            if ((ca & cb & cc & 63u) == 0u) {{
                uint layer = cc >> 6u;
                uint base = {i}u * _sg_vertex_count;
                _sg_triangles[({i}u * ranges + t) * {ASSEMBLY_RANGE}u + stored[{i}]] = uvec4(base + c, base + a, base + b, layer);
                stored[{i}] += 1u;
                counts[{i}] += {count_layer};
            }}
        }}
",
                ca = code("a"),
                cb = code("b"),
                cc = code("c"),
                count_layer = packed_layer_count("layer"),
            )
        })
        .collect();
    let bindings = bindings::declarations(
        bindings::assembly_slots(AssemblyInput::PackedCodes).numbered(),
        "\n",
    );
    format!(
        "#version 450 core
layout(local_size_x = {WORKGROUP}) in;
{bindings}void main() {{
    uint t = gl_GlobalInvocationID.x;
    uint begin = t * {ASSEMBLY_RANGE}u;
    if (begin >= _sg_primitive_count) {{ return; }}
    uint end = min(begin + {ASSEMBLY_RANGE}u, _sg_primitive_count);
    uint ranges = (_sg_primitive_count + {ASSEMBLY_RANGE}u - 1u) / {ASSEMBLY_RANGE}u;
    uint stored[6] = uint[6](0u, 0u, 0u, 0u, 0u, 0u);
    uvec3 counts[6] = uvec3[6](uvec3(0u), uvec3(0u), uvec3(0u), uvec3(0u), uvec3(0u), uvec3(0u));
    for (uint primitive = begin; primitive < end; primitive++) {{
        uint a = _sg_indices[primitive * 3u];
        uint b = _sg_indices[primitive * 3u + 1u];
        uint c = _sg_indices[primitive * 3u + 2u];
        uvec2 wa = _sg_vs_codes[a];
        uvec2 wb = _sg_vs_codes[b];
        uvec2 wc = _sg_vs_codes[c];
{instances}    }}
    for (uint i = 0u; i < 6u; i++) {{
        if (i < _sg_instance_count) {{ _sg_group_counts[i * ranges + t] = uvec4(counts[i], stored[i]); }}
    }}
}}
"
    )
}

/// The pass-through vertex shader of the rasterisation. The compaction wrote each face's
/// triangles as an index list into the vertex records, so vertex `i` of the indexed draw is
/// record `i`, and the rasteriser's vertex cache shares vertices as it would natively. Its
/// outputs feed the fragment shader at the fragment shader's own input locations.
pub fn raster_shader(record: &Record, fragment_inputs: &[StageVarying]) -> Result<String, String> {
    let mut declarations = String::new();
    let mut stores = String::new();
    for (index, input) in fragment_inputs.iter().enumerate() {
        let field: &Field = record.field(&input.key).ok_or_else(|| {
            format!(
                "the fragment shader reads `{}`, which the stage before it does not write",
                input.key
            )
        })?;
        let part = field.whole().ok_or_else(|| {
            format!(
                "`{}`: the rasteriser hands the fragment shader only scalars and vectors",
                input.key
            )
        })?;
        let location = input.location.unwrap_or(index as u32);
        let flat = if input.integer { "flat " } else { "" };
        declarations.push_str(&format!(
            "layout(location = {location}) {flat}out {} _sg_out{index};\n",
            input.ty
        ));
        stores.push_str(&format!(
            "    _sg_out{index} = {};\n",
            part.load_vec4("_sg_record", "0u")
        ));
    }
    let bindings = bindings::declarations(bindings::raster_slots().numbered(), "\n");
    Ok(format!(
        "#version 450 core
{bindings}{declarations}
void main() {{
    uint base = uint(gl_VertexIndex) * {stride4}u;
    // Whole vec4s, each loaded once, then taken apart.
    vec4 _sg_record[{stride4}];
    for (uint _sg_j = 0u; _sg_j < {stride4}u; _sg_j++) {{ _sg_record[_sg_j] = _sg_vertices[base + _sg_j]; }}
    gl_Position = _sg_record[{position}u];
{stores}}}
",
        stride4 = record.stride / 4,
        position = POSITION_OFFSET / 4,
    ))
}

/// GLSL of one triangle of layer `layer` in a plain update's packed per-layer counts of a
/// group: layers 0 to 5 in the 16-bit halves of a `uvec3`, other layers (which no face
/// draws) nowhere. A group holds at most 32 invocations of 254 triangles, well under 2^16.
/// The compaction's `count_packed` pass then reads one word per group instead of walking
/// the group's triangles.
fn packed_layer_count(layer: &str) -> String {
    format!(
        "(({layer}) < 6u ? uvec3(equal(uvec3(({layer}) >> 1u), uvec3(0u, 1u, 2u))) << ((({layer}) & 1u) * 16u) : uvec3(0u))"
    )
}

/// Groups of slots (a geometry-stage thread's or invocation's, or an assembly thread's range
/// of primitives) each compaction thread walks.
pub const COMPACTION_RANGE: u32 = 64;

/// The passes of the order-preserving compaction of triangle slots per layer, so that
/// each face's pass draws only its own triangles (indexed and indirect):
///
/// - `count`: each thread counts, per layer, the triangles of its range of groups (a group
///   is one geometry-stage thread's slots, or one invocation's when inspected, or one
///   assembly thread's, of which the group's count says how many hold a triangle; the
///   uniform says how many slots a group has);
/// - `count_packed`: the same count for a plain update, from each group's packed per-layer
///   counts (see `packed_layer_count`), without walking the group's triangles;
/// - `scan`: one thread per layer turns the counts into offsets and writes the layer's
///   indexed draw into the indirect arguments;
/// - `scatter`: each thread walks its range again and writes its triangles' vertex indices,
///   in order, at its offsets in its layer's run; thread 0 writes every layer's first index.
///
/// Each thread's range is walked serially and ranges are in slot order, so GL's primitive
/// order survives without atomics.
pub fn compaction_shader(phase: &str) -> String {
    let used = "_sg_group_counts[g].w";
    let walk = |action: &str| {
        format!(
            "    uint end = min((t + 1u) * {COMPACTION_RANGE}u, _sg_group_count);
    for (uint g = t * {COMPACTION_RANGE}u; g < end; g++) {{
        uint used = min({used}, _sg_group_size);
        for (uint k = 0u; k < used; k++) {{
            uvec4 tri = _sg_slots[g * _sg_group_size + k];
            if (tri.x != {UNUSED}u && tri.w < 6u && (tri.z & {CULLED}u) == 0u) {{ {action} }}
        }}
    }}"
        )
    };
    let body = match phase {
        "count_packed" => format!(
            "    if (t >= _sg_thread_count) {{ return; }}
    uint end = min((t + 1u) * {COMPACTION_RANGE}u, _sg_group_count);
    uvec3 low = uvec3(0u);
    uvec3 high = uvec3(0u);
    for (uint g = t * {COMPACTION_RANGE}u; g < end; g++) {{
        uvec3 packed = _sg_group_counts[g].xyz;
        low += packed & uvec3(65535u);
        high += packed >> uvec3(16u);
    }}
    _sg_counts[t * 6u] = low.x; _sg_counts[t * 6u + 1u] = high.x;
    _sg_counts[t * 6u + 2u] = low.y; _sg_counts[t * 6u + 3u] = high.y;
    _sg_counts[t * 6u + 4u] = low.z; _sg_counts[t * 6u + 5u] = high.z;"
        ),
        "count" => format!(
            "    if (t >= _sg_thread_count) {{ return; }}
    uint c[6] = uint[6](0u, 0u, 0u, 0u, 0u, 0u);
{}
    for (uint l = 0u; l < 6u; l++) {{ _sg_counts[t * 6u + l] = c[l]; }}",
            walk("c[tri.w] += 1u;")
        ),
        "scan" => "    if (t >= 6u) { return; }
    uint running = 0u;
    for (uint i = 0u; i < _sg_thread_count; i++) {
        uint v = _sg_counts[i * 6u + t];
        _sg_counts[i * 6u + t] = running;
        running += v;
    }
    _sg_args[t * 5u] = running * 3u;
    _sg_args[t * 5u + 1u] = 1u;
    _sg_args[t * 5u + 3u] = 0u;
    _sg_args[t * 5u + 4u] = 0u;"
            .to_owned(),
        _ => format!(
            "    if (t >= _sg_thread_count) {{ return; }}
    uint base[6];
    uint sum = 0u;
    for (uint l = 0u; l < 6u; l++) {{ base[l] = sum; sum += _sg_args[l * 5u] / 3u; }}
    if (t == 0u) {{ for (uint l = 0u; l < 6u; l++) {{ _sg_args[l * 5u + 2u] = base[l] * 3u; }} }}
    uint o[6];
    // A range with no triangle returns at once: the faces' triangles come in runs of
    // primitives, so most ranges of a layered draw are empty, and walking one costs a
    // load per group.
    bool empty = true;
    for (uint l = 0u; l < 6u; l++) {{
        o[l] = base[l] + _sg_counts[t * 6u + l];
        uint next = base[l] + (t + 1u < _sg_thread_count ? _sg_counts[(t + 1u) * 6u + l] : _sg_args[l * 5u] / 3u);
        empty = empty && next == o[l];
    }}
    if (empty) {{ return; }}
{}",
            walk("uint at = o[tri.w] * 3u; _sg_indices[at] = tri.x; _sg_indices[at + 1u] = tri.y; _sg_indices[at + 2u] = tri.z; o[tri.w] += 1u;")
        ),
    };
    let bindings = bindings::declarations(bindings::compaction_slots().numbered(), "\n");
    format!(
        "#version 450 core
layout(local_size_x = {WORKGROUP}) in;
{bindings}void main() {{
    uint t = gl_GlobalInvocationID.x;
{body}
}}
"
    )
}
