#version 450 core
// Unusual case task3/emit_helper_struct_ternary: the input vertex copied into a struct by a
// helper with an out parameter, emitted by another helper (EmitVertex() inside, an inout
// counter); the view-projection built column by column; the vertex index and the layer
// picked by ternaries inside the emitting loop.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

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

struct Vertex {
    vec4 position;
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
};

void fetch(int i, out Vertex v)
{
    v.position = gl_in[i].gl_Position;
    v.position_ws = in_data[i].position_ws;
    v.normal_ws = in_data[i].normal_ws;
    v.tex_coord = in_data[i].tex_coord;
}

void send(Vertex v, mat4 vp, int layer, inout int sent)
{
    gl_Layer = layer;
    gl_Position = vp * v.position;
    out_data.position_ws = v.position_ws;
    out_data.normal_ws = v.normal_ws;
    out_data.tex_coord = v.tex_coord;
    EmitVertex();
    sent = sent + 1;
}

void main()
{
    mat4 vp = mat4(0.0);
    for (int c = 0; c < 4; c++)
        vp[c] = cube_projection * cube_views[gl_InvocationID][c];

    int sent = 0;
    for (int k = 0; k < 3; k++) {
        Vertex v;
        fetch(k == 0 ? 2 : k - 1, v); // 2, 0, 1: the same triangle
        send(v, vp, gl_InvocationID < 3 ? gl_InvocationID : gl_InvocationID + 0, sent);
    }
    if (sent > 0)
        EndPrimitive();
}
