#version 450 core
// Three strips: 3 vertices (one triangle), 2 vertices (nothing), 3 vertices with no
// EndPrimitive() after them (one triangle, by the implicit end).
layout(triangles) in;
layout(triangle_strip, max_vertices = 8) out;
in vec3 v_position[];
out vec3 g_position;
void emit(float x, int layer)
{
    gl_Layer = layer;
    gl_Position = vec4(x, 0.0, 0.0, 1.0);
    g_position = v_position[0];
    EmitVertex();
}
void main()
{
    emit(0.0, 0); emit(1.0, 0); emit(2.0, 0);
    EndPrimitive();
    emit(10.0, 1); emit(11.0, 1);
    EndPrimitive();
    emit(20.0, 3); emit(21.0, 3); emit(22.0, 3);
}
