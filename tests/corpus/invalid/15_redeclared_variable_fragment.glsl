// expect-error: 13:11 'N' is declared twice in the same scope
#version 450 core

uniform vec3 material_color;

in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normal);
    float N = 1.0;
    final_color = vec4(material_color * N, 1.0);
}
