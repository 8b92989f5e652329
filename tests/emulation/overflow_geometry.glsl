#version 450 core
// Five EmitVertex() calls with max_vertices = 3: the last two are dropped.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 v_position[];
out vec3 g_position;
void main()
{
    for (int i = 0; i < 5; i++) {
        gl_Layer = 0;
        gl_Position = vec4(float(i), 0.0, 0.0, 1.0);
        g_position = v_position[0];
        EmitVertex();
    }
}
