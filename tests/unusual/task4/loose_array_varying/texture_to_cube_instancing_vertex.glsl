#version 450 core
// Unusual case task4/loose_array_varying (vertex part): the reference, with the texture
// coordinates also in a loose output array, out float uv[2], which the geometry shader reads
// as the array of arrays in float uv[][2].

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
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

// The face (and layer) of this instance, read by the geometry shader.
flat out int vs_layer;

out float uv[2];

void main()
{
    int face = gl_InstanceID;
    vec4 position_ws = model * vec4(position, 1.0);

    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    vs_layer = face;
    uv[0] = tex_coord.s;
    uv[1] = tex_coord.t;

    gl_Position = cube_projection * cube_views[face] * position_ws;
}
