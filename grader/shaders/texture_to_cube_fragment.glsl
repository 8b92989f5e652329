#version 450 core

// Framework shader for Tasks 2 to 5: lights an object rendered into a cube-map
// face. The lighting is the same as in object_fragment.glsl.

layout(binding = 1) uniform sampler2D object_texture;

uniform vec3 material_color;
uniform bool use_texture; // When false, material_color is used instead of the texture.

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data;

out vec4 final_color;

// The direction towards the light, in world space (normalised in main).
const vec3 light_direction = vec3(0.3, 1.0, 0.5);
const float ambient = 0.2;

void main()
{
    vec3 N = normalize(in_data.normal_ws);
    vec3 L = normalize(light_direction);
    float diffuse = max(dot(N, L), 0.0);

    vec3 albedo = use_texture ? texture(object_texture, in_data.tex_coord).rgb : material_color;

    final_color = vec4(albedo * (ambient + (1.0 - ambient) * diffuse), 1.0);
}
