#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Unusual case task5-skybox/ternary_comma_swizzle_do_while: the rotation matrix assembled row by
// row in a do-while, the face found by a two-counter loop, swizzles on the left, comma and ternary.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    int face = -1;
    for (int lo = 0, hi = 5; lo <= hi; lo++, hi--) {
        if (lo == gl_InstanceID) { face = lo; break; }
        if (hi == gl_InstanceID) { face = hi; break; }
    }

    mat4 v = cube_views[face < 0 ? 0 : face];
    mat4 r = mat4(0.0);
    int row = 0;
    do {
        r[0][row] = v[0][row], r[1][row] = v[1][row], r[2][row] = v[2][row];
    } while (++row < 3);
    r[3].w = 1.0;

    vec4 c = cube_projection * r * vec4(position, 1.0);
    out_data.direction.xzy = position.xzy;
    gl_Layer = face;
    gl_Position.wzyx = c.wwyx;
}
