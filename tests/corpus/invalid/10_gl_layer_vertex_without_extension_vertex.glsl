// expect-error: 16:5 gl_Layer in a vertex shader needs #extension GL_ARB_shader_viewport_layer_array (or GL_AMD_vertex_shader_layer)
#version 450 core

// The #extension GL_ARB_shader_viewport_layer_array line is missing.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

void main()
{
    gl_Layer = gl_InstanceID;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * vec4(position, 1.0);
}
