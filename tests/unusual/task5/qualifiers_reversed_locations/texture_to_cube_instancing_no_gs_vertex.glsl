#version 450 core
#extension GL_ARB_shader_viewport_layer_array : enable
// Unusual case task5/qualifiers_reversed_locations: attribute locations in reverse order, instance-
// named uniform blocks with split layout qualifiers, precision, precise and invariant, explicit smooth.

precision highp float;

layout(location = 2) in vec3 position;
layout(location = 1) in mediump vec3 normal;
layout(location = 0) in highp vec2 tex_coord;

layout(binding = 1) layout(std140) uniform ModelData {
    highp mat4 model;
    highp mat4 normal_matrix;
} object;

layout(std140) layout(binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
} cube;

out VertexData {
    smooth vec3 position_ws;
    smooth vec3 normal_ws;
    smooth vec2 tex_coord;
} out_data;

invariant gl_Position;

void to_world(const in vec3 p, const in vec3 n, out vec4 p_ws, out vec3 n_ws)
{
    precise vec4 q = object.model * vec4(p, 1.0);
    p_ws = q;
    n_ws = mat3(object.normal_matrix) * n;
}

void main()
{
    precise vec4 p;
    vec3 n;
    to_world(position, normal, p, n);
    out_data.position_ws = p.xyz;
    out_data.normal_ws = n;
    out_data.tex_coord = tex_coord;
    gl_Layer = gl_InstanceID;
    gl_Position = cube.cube_projection * cube.cube_views[gl_Layer] * p;   // gl_Layer read back
}
