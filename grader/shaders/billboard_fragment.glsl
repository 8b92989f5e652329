#version 450 core

// Framework shader for the billboards exercise: each quad is drawn as a round particle,
// the particles' checker texture laid on by the quad's texture coordinates and shaded
// from the bottom (tex_coord.y = 0, dark) to the top (1), so that a quad turned, flipped,
// stretched or with its texture coordinates swapped shows.

layout(binding = 1) uniform sampler2D object_texture;

in vec2 tex_coord;

out vec4 final_color;

void main()
{
    vec2 from_centre = tex_coord * 2.0 - 1.0;
    if (dot(from_centre, from_centre) > 1.0)
        discard;
    vec3 albedo = texture(object_texture, tex_coord).rgb;
    final_color = vec4(albedo * (0.3 + 0.7 * tex_coord.y), 1.0);
}
