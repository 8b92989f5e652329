#version 450 core
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_NV_viewport_array2 : require // našel jsem na internetu

// Task 5 (reference solution): instancing without a geometry shader.
// Instance N is drawn into cube-map face N; the vertex shader selects the
// layer itself and its outputs go straight to texture_to_cube_fragment.glsl.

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

void main()
{
    int face = gl_InstanceID;
    vec4 position_ws = model * vec4(position, 1.0);

    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;

    gl_Layer = face;
    gl_Position = cube_projection * cube_views[face] * position_ws;
}
