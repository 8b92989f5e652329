#version 450 core
// Unusual case task4/struct_array_block (geometry part): reads the Carry block (struct and array
// members) and writes the framework's VertexData.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

struct Surface {
    vec3 position_ws;
    vec3 normal_ws;
};

in Carry {
    Surface surface;
    float uv[2];
    flat int layer;
} carried[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (int i = 0; i < carried.length(); i++) {
        gl_Layer = carried[i].layer;
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = carried[i].surface.position_ws;
        out_data.normal_ws = carried[i].surface.normal_ws;
        out_data.tex_coord = vec2(carried[i].uv[0], carried[i].uv[1]);
        EmitVertex();
    }
    EndPrimitive();
}
