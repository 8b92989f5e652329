#version 450 core
in vec3 g_position;
out vec4 final_color;
void main()
{
    final_color = vec4(g_position * 0.5 + 0.5, 1.0);
}
