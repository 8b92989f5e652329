// expect-error: 5:1 the output layout declares no max_vertices (Mesa compiles this and only fails at link: "geometry shader didn't declare max_vertices"; a program has one geometry shader here, so the grader can report it at compile time)
#version 450 core

layout(triangles) in;
layout(triangle_strip) out;

in vec3 vs_normal[];

out vec3 gs_normal;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Position = gl_in[i].gl_Position;
        gs_normal = vs_normal[i];
        EmitVertex();
    }
    EndPrimitive();
}
