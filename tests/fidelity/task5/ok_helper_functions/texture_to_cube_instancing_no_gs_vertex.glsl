#version 450 core
// Fidelity case task5/ok_helper_functions: correct, written differently: helper functions for the world position and the projection, the normal matrix computed in the shader.
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_ARB_shader_viewport_layer_array : require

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

vec4 to_world(vec3 p)
{
    return model * vec4(p, 1.0);
}

vec4 to_face(int face, vec4 world)
{
    return cube_projection * cube_views[face] * world;
}

void main()
{
    vec4 world = to_world(position);
    out_data.position_ws = world.xyz;
    out_data.normal_ws = transpose(inverse(mat3(model))) * normal;
    out_data.tex_coord = tex_coord;
    gl_Position = to_face(gl_InstanceID, world);
    gl_Layer = gl_InstanceID;
}
