#version 450 core
// Writing gl_Layer in a vertex shader needs this extension.
#extension GL_ARB_shader_viewport_layer_array : require

// Task 5 (optional): the skybox drawn with six instances and no geometry shader.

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
    out_data.direction = position;

    // TODO Task 5 (optional): Use gl_InstanceID as the face index: write it to
    // gl_Layer and rotate with that face's view matrix. At the moment every
    // instance is drawn into face 0.
    gl_Position = (cube_projection * mat4(mat3(cube_views[0])) * vec4(position, 1.0)).xyww;
}
