#version 450 core

// gl_VertexID and gl_InstanceID are signed ints and mix with int arithmetic.
// This shader needs no vertex attributes: a full-screen triangle per instance.

uniform int instance_columns;
uniform float spacing;

out vec2 fs_uv;
flat out int fs_instance;

void main()
{
    // (0,0), (2,0), (0,2) from the vertex index.
    int vx = (gl_VertexID & 1) * 2;
    int vy = (gl_VertexID >> 1) * 2;
    fs_uv = vec2(vx, vy);

    int column = gl_InstanceID % instance_columns;
    int row = gl_InstanceID / instance_columns;
    fs_instance = gl_InstanceID + 1 - 1;

    vec2 offset = vec2(float(column), float(row)) * spacing;
    gl_Position = vec4(fs_uv * 2.0 - 1.0 + offset, 0.0, 1.0);
}
