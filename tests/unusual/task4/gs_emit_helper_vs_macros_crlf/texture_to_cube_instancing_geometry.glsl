#version 450 core
// Unusual case task4/gs_emit_helper_vs_macros_crlf (geometry part): EmitVertex() in a helper
// with an out parameter and an inout counter; the vertices sent 2, 0, 1 (the same triangle)
// by (k + 2) % 3; the layer from the vertex with a ternary.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

flat in int vs_layer[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void pass_vertex(int i, out int layer, inout int sent)
{
    layer = vs_layer[i] >= 0 ? vs_layer[i] : 0;
    gl_Layer = layer;
    gl_Position = gl_in[i].gl_Position;
    out_data.position_ws = in_data[i].position_ws;
    out_data.normal_ws = in_data[i].normal_ws;
    out_data.tex_coord = in_data[i].tex_coord;
    EmitVertex();
    ++sent;
}

void main()
{
    int sent = 0, layer;
    for (int k = 0; k < 3; k++)
        pass_vertex((k + 2) % 3, layer, sent);
    EndPrimitive();
}
