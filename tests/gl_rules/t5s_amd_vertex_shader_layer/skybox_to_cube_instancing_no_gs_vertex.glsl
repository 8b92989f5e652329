#version 450 core
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_AMD_vertex_shader_layer : require

// Task 5, optional part (reference solution): the skybox drawn with six
// instances and no geometry shader; instance N goes to cube-map face N.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    int face = gl_InstanceID;

    out_data.direction = position;

    gl_Layer = face;
    gl_Position = (cube_projection * mat4(mat3(cube_views[face])) * vec4(position, 1.0)).xyww;
}
