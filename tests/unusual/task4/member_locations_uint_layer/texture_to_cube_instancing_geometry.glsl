#version 450 core
// Unusual case task4/member_locations_uint_layer (geometry part): reads Interstage with the
// same member locations under another instance name, and the uint layer at location 4 under
// another name (matched by location).

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in Interstage {
    layout(location = 0) vec3 p;
    layout(location = 1) vec3 n;
    layout(location = 2) vec2 uv;
} from_vs[];

layout(location = 4) flat in uint face_of_vertex[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (uint i = 0u; i < 3u; i++) {
        gl_Layer = int(face_of_vertex[i]);
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = from_vs[i].p;
        out_data.normal_ws = from_vs[i].n;
        out_data.tex_coord = from_vs[i].uv;
        EmitVertex();
    }
    EndPrimitive();
}
