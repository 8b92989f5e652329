// expect-error: 12:24 undeclared identifier 'fs_normall' (a typo for fs_normal)
#version 450 core

uniform vec3 material_color;

in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normall);
    final_color = vec4(material_color * max(N.y, 0.0), 1.0);
}
