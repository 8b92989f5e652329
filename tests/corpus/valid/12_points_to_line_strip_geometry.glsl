#version 450 core

// A geometry shader with points in and a line strip out: each point becomes a
// short cross-shaped set of line strips.

layout(points) in;
layout(line_strip, max_vertices = 4) out;

uniform float half_size;

in vec3 vs_color[];

out vec3 gs_color;

void main()
{
    vec4 center = gl_in[0].gl_Position;

    gs_color = vs_color[0];
    gl_Position = center + vec4(-half_size, 0.0, 0.0, 0.0);
    EmitVertex();
    gs_color = vs_color[0];
    gl_Position = center + vec4(half_size, 0.0, 0.0, 0.0);
    EmitVertex();
    EndPrimitive();

    gs_color = vs_color[0];
    gl_Position = center + vec4(0.0, -half_size, 0.0, 0.0);
    EmitVertex();
    gs_color = vs_color[0];
    gl_Position = center + vec4(0.0, half_size, 0.0, 0.0);
    EmitVertex();
    EndPrimitive();
}
