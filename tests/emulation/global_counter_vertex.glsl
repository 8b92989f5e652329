#version 450 core
// Test shader: the reference solution with a global variable of its own. GL gives every
// invocation a fresh one, so `calls` is 1 and the layer right; one thread running every
// instance in turn would carry it over and send instance N to layer N(N+1).
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_ARB_shader_viewport_layer_array : require

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

int calls = 0;

void main()
{
    calls += 1;
    int face = gl_InstanceID;
    vec4 position_ws = model * vec4(position, 1.0);

    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;

    gl_Layer = face * calls;
    gl_Position = cube_projection * cube_views[face] * position_ws;
}
