#version 450 core
// Unusual case task4/noperspective_instance_blocks (vertex part): noperspective and centroid on the
// vertex-to-geometry block (the geometry shader's inputs are not interpolated, so nothing changes),
// instance-named uniform blocks, a hand-built normal matrix, invariant and precise.

layout(binding = 1, std140) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
} M;

layout(binding = 2, std140) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
} C;

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    noperspective vec3 position_ws;
    noperspective vec3 normal_ws;
    centroid vec2 tex_coord;
} out_data;

flat out highp int vs_layer;

invariant gl_Position;

mat3 upper_left(const mat4 m)
{
    return mat3(m[0].xyz, m[1].xyz, m[2].xyz);
}

void main()
{
    precise vec4 position_ws = M.model * vec4(position, 1.0);
    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = upper_left(M.normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    vs_layer = gl_InstanceID;
    gl_Position = C.cube_projection * C.cube_views[vs_layer] * position_ws;
}
