#version 450 core

// Framework shader for Task 1: passes the world-space position and normal
// to reflection_fragment.glsl.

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

out vec3 fs_position; // World space.
out vec3 fs_normal;   // World space, not normalised.

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);

    fs_position = position_ws.xyz;
    fs_normal = mat3(normal_matrix) * normal;

    gl_Position = projection * view * position_ws;
}
