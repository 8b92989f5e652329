// expect-error: 12:24 no texture() overload takes a samplerCube and a vec2
#version 450 core

layout(binding = 2) uniform samplerCube skybox_texture;

in vec2 fs_tex_coord;

out vec4 final_color;

void main()
{
    final_color = vec4(texture(skybox_texture, fs_tex_coord).rgb, 1.0);
}
