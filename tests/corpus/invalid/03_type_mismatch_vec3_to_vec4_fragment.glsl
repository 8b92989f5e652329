// expect-error: 10:19 type mismatch: a vec3 assigned to the vec4 final_color (Mesa reports the column of the left-hand side)
#version 450 core

uniform vec3 material_color;

out vec4 final_color;

void main()
{
    final_color = material_color;
}
