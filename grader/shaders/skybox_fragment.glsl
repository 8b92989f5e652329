#version 330 core
// Binding layouts on samplers are not part of GLSL 3.30; this extension adds them.
#extension GL_ARB_shading_language_420pack : require

// Framework shader: samples the skybox cube map in the interpolated direction.

layout(binding = 2) uniform samplerCube skybox_texture;

in vec3 fs_direction;

out vec4 final_color;

void main()
{
    final_color = vec4(texture(skybox_texture, fs_direction).rgb, 1.0);
}
