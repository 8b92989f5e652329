#version 450 core
// Unusual case task4/float_layer_column_matrix (geometry part): the float layer rounded back
// to an int (int(x + .5)), read from the first vertex once, before the copy loop.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

in float layer_f[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    int layer = int(layer_f[0] + .5);
    for (int i = 0; i < 3; i++) {
        gl_Layer = layer;
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
