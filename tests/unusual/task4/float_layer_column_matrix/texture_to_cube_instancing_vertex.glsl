#version 450 core
// Unusual case task4/float_layer_column_matrix (vertex part): the layer passed on as a plain
// (smooth) float, the view-projection built column by column in a while loop, numbers as
// 1e0, 0x0 and 4u.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

out float layer_f; // a GS input is not interpolated: each vertex's own value arrives

void main()
{
    mat4 vp;
    uint c = 0x0u;
    while (c < 4u) {
        vp[c] = cube_projection * cube_views[gl_InstanceID][c];
        c++;
    }
    vec4 position_ws = model * vec4(position, 1e0);
    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    layer_f = float(gl_InstanceID);
    gl_Position = vp * position_ws;
}
