#version 450 core
// Unusual case task4/loose_array_varying (geometry part): the texture coordinates from the
// loose input array of arrays in float uv[][2].

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

flat in int vs_layer[];

in float uv[][2];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        // All three vertices come from the same instance, so they share one layer.
        gl_Layer = vs_layer[i];
        gl_Position = gl_in[i].gl_Position;

        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = vec2(uv[i][0], uv[i][1]);

        EmitVertex();
    }
    EndPrimitive();
}
