#version 450 core
// Unusual case task4/matrix_array_members (vertex part): the vertex shader hands the geometry
// shader matrices and arrays: the normal matrix as a mat3, a mat2 that swaps, the texture
// coordinates in a vec2[2], a flat ivec2 and a loose mat4 the geometry shader never reads.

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

out Frame {
    mat3 normal_basis;
    vec3 normal_os;
    mat2 swap;
    vec2 uvs[2];
    vec4 position_ws;
} frame;

flat out ivec2 faces;

out mat4 never_read;

void main()
{
    int face = gl_InstanceID;
    frame.position_ws = model * vec4(position, 1.0);
    frame.normal_basis = mat3(normal_matrix);
    frame.normal_os = normal;
    frame.swap = mat2(0.0, 1.0, 1.0, 0.0);
    frame.uvs[0] = tex_coord;
    frame.uvs[1] = tex_coord.ts;
    faces = ivec2(face, 5 - face);
    never_read = mat4(2.0);
    gl_Position = cube_projection * cube_views[face] * frame.position_ws;
}
