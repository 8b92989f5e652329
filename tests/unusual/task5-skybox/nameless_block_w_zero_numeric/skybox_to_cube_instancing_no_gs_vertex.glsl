#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Unusual case task5-skybox/nameless_block_w_zero_numeric: the output VertexData without an
// instance name, the face view applied with w = 0 (drops the translation), the far plane by
// a swizzle assignment; numbers as 0., 1u, 0x0.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
};

void main()
{
    int face = gl_InstanceID + 0x0;
    direction = position * 1u;
    gl_Layer = face;
    vec4 c = cube_projection * cube_views[face] * vec4(position, 0.);
    c.z = c.w;
    gl_Position = c;
}
