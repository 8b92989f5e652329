#version 450 core
// Fidelity case task3/ok_helper_unrolled_vertices: correct, written differently: a helper emits one vertex and is called three times.

// Task 3 (reference solution): an instanced geometry shader.
// The shader runs six times per input triangle (invocations = 6); each
// invocation emits one triangle into the face given by gl_InvocationID.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void emit(int corner)
{
    out_data.position_ws = in_data[corner].position_ws;
    out_data.normal_ws = in_data[corner].normal_ws;
    out_data.tex_coord = in_data[corner].tex_coord;
    gl_Layer = gl_InvocationID;
    gl_Position = cube_projection * (cube_views[gl_InvocationID] * gl_in[corner].gl_Position);
    EmitVertex();
}

void main()
{
    emit(0);
    emit(1);
    emit(2);
    EndPrimitive();
}
