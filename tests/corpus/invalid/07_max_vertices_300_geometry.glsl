// expect-error: 8:31 max_vertices = 300 exceeds GL's minimum MAX_GEOMETRY_OUTPUT_VERTICES of 256 (Mesa llvmpipe accepts it: its limit is 1024; the grader enforces the portable minimum). Only one float per vertex is written, so 300 components stay under the 1024 total-component minimum
#version 450 core

// A transform-feedback style shader: one float per emitted point, no gl_Position,
// so the only limit exceeded is the vertex count.

layout(points) in;
layout(points, max_vertices = 300) out;

in float vs_seed[];

out float gs_value;

void main()
{
    for (int i = 0; i < 300; i++) {
        gs_value = vs_seed[0] + float(i);
        EmitVertex();
    }
}
