#version 450 core
// gl_Layer and gl_ViewportIndex in a vertex shader need this extension.
#extension GL_ARB_shader_viewport_layer_array : require
// Note: GLSL 4.60 needs an OpenGL 4.6 driver. Mesa llvmpipe 22.3 offers GL 4.5 and
// rejects the version line unless run with MESA_GLSL_VERSION_OVERRIDE=460.

in vec3 position;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

void main()
{
    int face = gl_InstanceID % 6;
    gl_Layer = face;
    gl_ViewportIndex = 0;
    gl_Position = cube_projection * cube_views[face] * vec4(position + cube_center, 1.0);
}
