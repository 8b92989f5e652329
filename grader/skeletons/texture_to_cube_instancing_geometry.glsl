#version 450 core

// Task 4, geometry part: copy each triangle and send it to the right layer.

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
        // TODO Task 4: Set gl_Layer from the layer the vertex shader chose.
        gl_Position = gl_in[i].gl_Position;

        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;

        EmitVertex();
    }
    EndPrimitive();
}
