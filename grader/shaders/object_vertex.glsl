#version 330 core
// Binding layouts on uniform blocks are not part of GLSL 3.30; this extension adds them.
#extension GL_ARB_shading_language_420pack : require

// Framework shader: draws a textured object in the normal camera view.
// All outputs are in world space, so the fragment shader can light in world space.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out vec3 fs_position;
out vec3 fs_normal;
out vec2 fs_tex_coord;

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);

    fs_position = position_ws.xyz;
    fs_normal = mat3(normal_matrix) * normal;
    fs_tex_coord = tex_coord;

    gl_Position = projection * view * position_ws;
}
