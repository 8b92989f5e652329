#version 450 core
#extension GL_ARB_shader_viewport_layer_array : required

// Task 5 (skybox) - 6 instanci, zadny GS

layout(std140, binding = 2) uniform CubeMapData
{
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

out VertexData
{
    vec3 direction;
} out_data;

void main()
{
    int face = gl_InstanceID;
    mat4 rotation = mat4(mat3(cube_views[face])); // bez posunutí

    out_data.direction = position;

    gl_Layer = face;
    gl_Position = (cube_projection * rotation * vec4(position, 1.0)).xyww;
}
