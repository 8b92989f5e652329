// expect-error: 4:33 invocations = 40 exceeds MAX_GEOMETRY_SHADER_INVOCATIONS (GL minimum 32; Mesa's limit is also 32)
#version 450 core

layout(triangles, invocations = 40) in;
layout(triangle_strip, max_vertices = 3) out;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = gl_InvocationID;
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
