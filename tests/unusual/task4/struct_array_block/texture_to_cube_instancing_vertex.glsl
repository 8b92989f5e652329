#version 450 core
// Unusual case task4/struct_array_block (vertex part): the vertex shader talks to the geometry
// shader through its own block, with a struct member, an array member and the flat layer.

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

struct Surface {
    vec3 position_ws;
    vec3 normal_ws;
};

out Carry {
    Surface surface;
    float uv[2];
    flat int layer;
} carry;

void main()
{
    vec4 p = model * vec4(position, 1.0);
    carry.surface = Surface(p.xyz, mat3(normal_matrix) * normal);
    carry.uv[0] = tex_coord.s;
    carry.uv[1] = tex_coord.t;
    carry.layer = gl_InstanceID;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * p;
}
