#version 330 core
// Binding layouts on uniform blocks are not part of GLSL 3.30; this extension adds them.
#extension GL_ARB_shading_language_420pack : require

// Framework shader: draws a unit cube around the camera as the skybox.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

in vec3 position;

// The direction from the centre of the cube, used to sample the skybox cube map.
out vec3 fs_direction;

void main()
{
    fs_direction = position;

    // mat4(mat3(view)) drops the camera translation, so the skybox never moves.
    // Writing w into z puts every skybox fragment on the far plane (depth 1.0).
    gl_Position = (projection * mat4(mat3(view)) * vec4(position, 1.0)).xyww;
}
