// expect-error: 11:5 EmitVertex() exists only in geometry shaders
#version 450 core

uniform vec3 material_color;

out vec4 final_color;

void main()
{
    final_color = vec4(material_color, 1.0);
    EmitVertex();
}
