// expect-error: 24:9 out_data.normal is not a member of the VertexData block (the member is normal_ws)
#version 450 core

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
