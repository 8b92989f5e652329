#version 450 core
// Unusual case task4/locations_renamed_layer (geometry part): layer_in[] is the vertex shader's
// instance_face, matched by layout(location = 7).

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

layout(location = 7) flat in int layer_in[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = layer_in[i];
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
