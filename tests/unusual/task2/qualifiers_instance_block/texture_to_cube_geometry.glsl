#version 450 core
// Unusual case task2/qualifiers_instance_block: an instance-named uniform block with two layout
// qualifiers, invariant and precise positions, precision qualifiers, explicit smooth outputs.

precision highp float;

layout(triangles) in;
layout(max_vertices = 18, triangle_strip) out;

layout(binding = 2) layout(std140) uniform CubeMapData {
    highp mat4 cube_projection;
    mediump mat4 cube_views[6];
    vec3 cube_center;
} cube;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    smooth highp vec3 position_ws; // smooth = the default, as in the fragment shader
    smooth vec3 normal_ws;
    smooth mediump vec2 tex_coord;
} out_data;

invariant gl_Position;

void project(const in mat4 view_projection, const int corner, out vec4 clip)
{
    precise vec4 p = view_projection * gl_in[corner].gl_Position;
    clip = p;
}

void copy_corner(in int corner)
{
    out_data.position_ws = in_data[corner].position_ws;
    out_data.normal_ws = in_data[corner].normal_ws;
    out_data.tex_coord = in_data[corner].tex_coord;
}

void advance(inout int counter) { counter += 1; }

void main()
{
    for (mediump int face = 0; face < 6; advance(face)) {
        highp mat4 vp = cube.cube_projection * cube.cube_views[face];
        for (int i = 0; i < 3; advance(i)) {
            gl_Layer = face;
            project(vp, i, gl_Position);
            copy_corner(i);
            EmitVertex();
        }
        EndPrimitive();
    }
}
