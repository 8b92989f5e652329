#version 450 core
#if defined(GL_ARB_shader_viewport_layer_array)
#extension GL_ARB_shader_viewport_layer_array : enable
#elif defined(GL_AMD_vertex_shader_layer)
#extension GL_AMD_vertex_shader_layer : enable
#else
#error "gl_Layer cannot be written from a vertex shader here"
#endif
// Unusual case task5-skybox/extension_elif_fallback: either extension that adds gl_Layer to the
// vertex shader, chosen by the predefined macros; precise, invariant and an instance-named block.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
} cube;

in highp vec3 position;

out VertexData {
    vec3 direction;
} out_data;

// The extension makes gl_Layer a member of the vertex shader's gl_PerVertex (its spec, revised
// after gitlab opengl/api issue 44): a redeclaration must list it or gl_Layer is gone.
out gl_PerVertex {
    invariant vec4 gl_Position;
    int gl_Layer;
};

void main()
{
    out_data.direction = position;
    gl_Layer = gl_InstanceID;
    precise vec4 clip = cube.cube_projection * mat4(mat3(cube.cube_views[gl_InstanceID])) * vec4(position, 1.0);
    gl_Position = clip.xyww;
}
