#version 450 core
// Fidelity case task5-skybox/ok_helper_function: correct, written differently: a helper projects onto a face; the layer is written before the position.
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_ARB_shader_viewport_layer_array : require

// Task 5, optional part (reference solution): the skybox drawn with six
// instances and no geometry shader; instance N goes to cube-map face N.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} out_data;

// The skybox vertex seen by face camera `face`, on the far plane.
vec4 sky_clip(int face, vec3 p)
{
    mat4 rotation_only = mat4(mat3(cube_views[face]));
    vec4 clip = cube_projection * rotation_only * vec4(p, 1.0);
    return clip.xyww;
}

void main()
{
    gl_Layer = gl_InstanceID;
    out_data.direction = position;
    gl_Position = sky_clip(gl_InstanceID, position);
}
