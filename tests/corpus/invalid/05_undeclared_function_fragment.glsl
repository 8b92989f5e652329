// expect-error: 13:24 call to the undeclared function 'shade'
#version 450 core

uniform vec3 material_color;

in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normal);
    final_color = vec4(shade(N, material_color), 1.0);
}
