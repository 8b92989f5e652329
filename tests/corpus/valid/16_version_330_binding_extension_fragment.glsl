#version 330 core
// GLSL 3.30 needs this extension for binding layouts on blocks and samplers.
#extension GL_ARB_shading_language_420pack : require

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(binding = 0) uniform samplerCube environment_map;
layout(binding = 1) uniform sampler2D object_texture;

uniform bool use_texture;
uniform vec3 material_color;
uniform float reflectivity;

in vec3 fs_position;
in vec3 fs_normal;
in vec2 fs_tex_coord;

out vec4 final_color;

void main()
{
    vec3 R = reflect(normalize(fs_position - eye_position), normalize(fs_normal));
    vec3 albedo = use_texture ? texture(object_texture, fs_tex_coord).rgb : material_color;
    final_color = vec4(mix(albedo, texture(environment_map, R).rgb, reflectivity), 1.0);
}
