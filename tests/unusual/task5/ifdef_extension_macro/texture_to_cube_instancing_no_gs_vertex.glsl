#version 450 core
#ifdef GL_ARB_shader_viewport_layer_array
#  extension GL_ARB_shader_viewport_layer_array : require
#else
#  error the driver cannot write gl_Layer from a vertex shader
#endif
// Unusual case task5/ifdef_extension_macro: the #extension directive is guarded by the macro the
// driver predefines for a supported extension; its value (1) is tested again in #if and in code.

#if GL_ARB_shader_viewport_layer_array == 1 && defined(GL_core_profile)
#  define LAYER_OUTPUT gl_Layer
#endif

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

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    const int available = GL_ARB_shader_viewport_layer_array;
    vec4 position_ws = model * vec4(position, 1.0);
    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    LAYER_OUTPUT = gl_InstanceID * available;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * position_ws;
}
