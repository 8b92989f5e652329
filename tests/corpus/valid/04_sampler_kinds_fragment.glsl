#version 450 core

// Combined samplers of several kinds, each on its own texture unit via binding.

layout(binding = 0) uniform samplerCube environment_map;
layout(binding = 1) uniform sampler2D object_texture;
layout(binding = 2) uniform sampler2DArray layered_texture;
layout(binding = 3) uniform sampler3D volume_texture;
layout(binding = 4) uniform isampler2D id_texture;
layout(binding = 5) uniform sampler2DShadow shadow_map;

in vec3 fs_position;
in vec3 fs_normal;
in vec2 fs_tex_coord;
in vec4 fs_shadow_coord;

out vec4 final_color;

void main()
{
    vec3 env = texture(environment_map, normalize(fs_normal)).rgb;
    vec3 albedo = texture(object_texture, fs_tex_coord).rgb;
    vec3 layer = texture(layered_texture, vec3(fs_tex_coord, 2.0)).rgb;
    float density = texture(volume_texture, fs_position * 0.1).r;
    int id = texelFetch(id_texture, ivec2(gl_FragCoord.xy), 0).r;
    float lit = textureProj(shadow_map, fs_shadow_coord);
    float shadow = texture(shadow_map, fs_shadow_coord.xyz / fs_shadow_coord.w);

    vec3 color = albedo * lit * shadow + 0.1 * env + 0.1 * layer + density;
    if (id == 0) {
        color = vec3(1.0, 0.0, 1.0);
    }
    final_color = vec4(color, 1.0);
}
