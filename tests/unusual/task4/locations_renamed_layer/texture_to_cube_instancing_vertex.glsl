#version 450 core
// Unusual case task4/locations_renamed_layer (vertex part): the layer varying has a location and a
// different name on each side, so GL links it by location; the attributes have locations too.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

layout(location = 7) flat out int instance_face;

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);
    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    instance_face = gl_InstanceID;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * position_ws;
}
