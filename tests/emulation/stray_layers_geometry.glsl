#version 450 core
// Test shader: the reference solution with each primitive's layer one face off, or
// not, or outside 0..5 at either end.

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

void main()
{
    for (int i = 0; i < 3; i++) {
        // All three vertices come from the same instance, so they share one layer.
        gl_Layer = vs_layer[i] + gl_PrimitiveIDIn % 3 - 1;
        gl_Position = gl_in[i].gl_Position;

        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;

        EmitVertex();
    }
    EndPrimitive();
}
