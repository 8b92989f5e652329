// expect-error: 16:20 a bool used as a float operand of '*' (GLSL has no implicit bool-to-float conversion; write float(use_texture)); Mesa reports the column of the whole expression, which starts at the same place
#version 450 core

layout(binding = 1) uniform sampler2D object_texture;

uniform bool use_texture;
uniform vec3 material_color;

in vec2 fs_tex_coord;

out vec4 final_color;

void main()
{
    vec3 tex = texture(object_texture, fs_tex_coord).rgb;
    float weight = use_texture * 1.0;
    final_color = vec4(mix(material_color, tex, weight), 1.0);
}
