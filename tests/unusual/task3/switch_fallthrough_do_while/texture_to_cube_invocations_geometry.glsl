#version 450 core
// Unusual case task3/switch_fallthrough_do_while: the face is counted by a switch that falls
// through from case 5 down to case 1; vertices are emitted by a do-while; early return guard.

layout(invocations = 6, triangles) in;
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

int face_of(int invocation)
{
    int face = 0;
    switch (invocation) {
    case 5: face++;
    case 4: face++;
    case 3: face++;
    case 2: face++;
    case 1: face++;
    case 0: break;
    default: face = -1;
    }
    return face;
}

void main()
{
    int face = face_of(gl_InvocationID);
    if (face < 0) return;

    mat4 vp = cube_projection * cube_views[face];
    int i = 2;
    do {
        int v = 2 - i;
        gl_Layer = face;
        gl_Position = vp * gl_in[v].gl_Position;
        out_data.position_ws = in_data[v].position_ws;
        out_data.normal_ws = in_data[v].normal_ws;
        out_data.tex_coord = in_data[v].tex_coord;
        EmitVertex();
    } while (i-- > 0);
    EndPrimitive();
}
