#version 450 core
// Unusual case task4/member_locations_uint_layer (vertex part): the VS-to-GS block is this
// program's own Interstage block with layout(location) on each member, instance-named
// to_gs; the layer a uint at location 4.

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

out Interstage {
    layout(location = 0) vec3 p;
    layout(location = 1) vec3 n;
    layout(location = 2) vec2 uv;
} to_gs;

layout(location = 4) flat out uint layer_u;

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);
    to_gs.p = position_ws.xyz;
    to_gs.n = mat3(normal_matrix) * normal;
    to_gs.uv = tex_coord;
    layer_u = uint(gl_InstanceID);
    gl_Position = cube_projection * cube_views[layer_u] * position_ws;
}
