#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Unusual case task5-skybox/column_loop_stpq_ternary: the rotation built column by column
// from the face view (r[c] = view[c].xyz) in a while loop with break, the layer by a
// ternary, the far plane written as .stqq (= .xyww).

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
    int face = gl_InstanceID < 6 ? gl_InstanceID : 5;
    mat4 view = cube_views[face];
    mat3 r;
    int c = 0;
    while (true) {
        r[c] = view[c].xyz;
        if (++c == 3)
            break;
    }
    out_data.direction = position;
    gl_Layer = face;
    gl_Position = (cube_projection * vec4(r * position, 1.0)).stqq;
}
