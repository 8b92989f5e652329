// expect-error: 8:31 max_vertices = 1100 exceeds the lab driver's GL_MAX_GEOMETRY_OUTPUT_VERTICES of 1024 (Mesa llvmpipe refuses it: "max_vertices (1100) exceeds GL_MAX_GEOMETRY_OUTPUT_VERTICES"). The file name keeps the 300 it had when the grader enforced GL's portable minimum of 256
#version 450 core

// A transform-feedback style shader: one float per emitted point, no gl_Position,
// so the only limit exceeded is the vertex count.

layout(points) in;
layout(points, max_vertices = 1100) out;

in float vs_seed[];

out float gs_value;

void main()
{
    for (int i = 0; i < 300; i++) {
        gs_value = vs_seed[0] + float(i);
        EmitVertex();
    }
}
