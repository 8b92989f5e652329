#version 450 core
// Unusual case task4/matrix_array_members (geometry part): rebuilds the framework's VertexData
// from the Frame block's matrices and arrays (a matrix times a vector, a matrix column, an
// array element) and takes the layer from a flat ivec2.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in Frame {
    mat3 normal_basis;
    vec3 normal_os;
    mat2 swap;
    vec2 uvs[2];
    vec4 position_ws;
} frames[];

flat in ivec2 faces[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    for (int i = 0; i < gl_in.length(); i++) {
        gl_Layer = (faces[i].x + 5 - faces[i].y) / 2;
        gl_Position = gl_in[i].gl_Position;
        out_data.position_ws = frames[i].position_ws.xyz;
        mat3 basis = frames[i].normal_basis;
        out_data.normal_ws = basis[0] * frames[i].normal_os.x
            + (basis * vec3(0.0, frames[i].normal_os.yz));
        out_data.tex_coord = 0.5 * (frames[i].swap * frames[i].uvs[1]) + 0.5 * frames[i].uvs[0];
        EmitVertex();
    }
    EndPrimitive();
}
