#version 450 core
// Unusual case task3/separate_const_layouts: four separate layout declarations whose values are
// constant expressions; the loop bound is gl_in.length().

const int FACES = 6;
const int PER_FACE = FACES / 2;

layout(triangles) in;
layout(invocations = FACES) in;
layout(triangle_strip) out;
layout(max_vertices = PER_FACE) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[FACES];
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

void main()
{
    const int n = gl_in.length();
    for (int i = 0; i < n; i++) {
        gl_Layer = gl_InvocationID;
        gl_Position = cube_projection * cube_views[gl_InvocationID] * gl_in[i].gl_Position;
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
