#version 330 core
// Binding layouts on samplers are not part of GLSL 3.30; this extension adds them.
#extension GL_ARB_shading_language_420pack : require

// Framework shader: simple diffuse lighting from a fixed directional light,
// multiplied by the object's texture (or by its material colour).

layout(binding = 1) uniform sampler2D object_texture;

uniform vec3 material_color;
uniform bool use_texture; // When false, material_color is used instead of the texture.

in vec3 fs_position;
in vec3 fs_normal;
in vec2 fs_tex_coord;

out vec4 final_color;

// The direction towards the light, in world space (normalised in main).
const vec3 light_direction = vec3(0.3, 1.0, 0.5);
const float ambient = 0.2;

void main()
{
    vec3 N = normalize(fs_normal);
    vec3 L = normalize(light_direction);
    float diffuse = max(dot(N, L), 0.0);

    vec3 albedo = use_texture ? texture(object_texture, fs_tex_coord).rgb : material_color;

    final_color = vec4(albedo * (ambient + (1.0 - ambient) * diffuse), 1.0);
}
