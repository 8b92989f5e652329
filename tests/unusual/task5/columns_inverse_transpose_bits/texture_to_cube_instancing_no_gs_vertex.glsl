#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Unusual case task5/columns_inverse_transpose_bits: the normal matrix recomputed as
// transpose(inverse(mat3(model))) (what normal_matrix holds), the view-projection built
// column by column, the face from uint bit operations, bool/int conversions.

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

void main()
{
    uint face = uint(gl_InstanceID) & 0x7u;
    bool in_range = face < 6u;
    int layer = int(in_range) * int(face);

    mat4 vp;
    for (int c = 0; c < 4; c++)
        vp[c] = cube_projection * cube_views[layer][c];

    vec4 position_ws = model * vec4(position, 1);
    out_data.position_ws = vec3(position_ws);
    out_data.normal_ws = transpose(inverse(mat3(model))) * normal;
    out_data.tex_coord = tex_coord;

    gl_Layer = layer;
    gl_Position = vp * position_ws;
}
