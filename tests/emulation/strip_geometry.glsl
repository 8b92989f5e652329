#version 450 core
// Four vertices in one strip: two triangles, the second with reversed parity.
layout(triangles) in;
layout(triangle_strip, max_vertices = 4) out;
in vec3 v_position[];
flat in int v_index[];
out vec3 g_position;
void main()
{
    for (int i = 0; i < 4; i++) {
        gl_Layer = 2;
        gl_Position = vec4(float(i), float(v_index[0]), 0.0, 1.0);
        g_position = v_position[0];
        EmitVertex();
    }
}
