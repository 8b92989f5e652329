#version 450 core

// Combined samplers passed to user functions as parameters.

layout(binding = 0) uniform samplerCube environment_map;
layout(binding = 1) uniform sampler2D object_texture;
layout(binding = 2) uniform samplerCube skybox_texture;

uniform float reflectivity;

in vec3 fs_normal;
in vec2 fs_tex_coord;

out vec4 final_color;

vec3 sample_env(samplerCube s, vec3 d)
{
    return texture(s, d).rgb;
}

// A sampler parameter forwarded to another function.
vec3 sample_both(samplerCube a, samplerCube b, vec3 d, float t)
{
    return mix(sample_env(a, d), sample_env(b, d), t);
}

vec4 sample_tiled(sampler2D s, vec2 uv, float tiles)
{
    return texture(s, fract(uv * tiles));
}

void main()
{
    vec3 d = normalize(fs_normal);
    vec3 env = sample_both(environment_map, skybox_texture, d, 0.25);
    vec3 albedo = sample_tiled(object_texture, fs_tex_coord, 4.0).rgb;
    final_color = vec4(mix(albedo, env, reflectivity), 1.0);
}
