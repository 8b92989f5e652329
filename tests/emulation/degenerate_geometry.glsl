#version 450 core
// Zero-area triangles: three identical vertices, and three collinear ones.
layout(triangles) in;
layout(triangle_strip, max_vertices = 6) out;
in vec3 v_position[];
out vec3 g_position;
void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = 0;
        gl_Position = vec4(0.25, 0.25, 0.5, 1.0);
        g_position = v_position[0];
        EmitVertex();
    }
    EndPrimitive();
    for (int i = 0; i < 3; i++) {
        gl_Layer = 1;
        gl_Position = vec4(-0.5 + 0.5 * float(i), 0.0, 0.5, 1.0);
        g_position = v_position[0];
        EmitVertex();
    }
}
