#version 450 core
// Three invocations per primitive: output order is by primitive, then invocation.
layout(triangles, invocations = 3) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 v_position[];
out vec3 g_position;
void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = gl_InvocationID;
        gl_Position = vec4(float(gl_PrimitiveIDIn), float(gl_InvocationID), float(i), 1.0);
        g_position = gl_in[i].gl_Position.xyz;
        EmitVertex();
    }
}
