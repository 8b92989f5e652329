#version 450 core
// A global variable of the shader's own: every invocation starts with a fresh one, as in
// GL, so each triangle counts its vertices from zero.
layout(triangles, invocations = 3) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 v_position[];
out vec3 g_position;
int emitted = 0;
void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = gl_InvocationID;
        gl_Position = vec4(float(gl_PrimitiveIDIn), float(gl_InvocationID), float(emitted), 1.0);
        g_position = gl_in[i].gl_Position.xyz;
        emitted += 1;
        EmitVertex();
    }
}
