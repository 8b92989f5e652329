#version 450 core
// Zápis gl_Layer ve vertex shaderu potřebuje toto rozšíření.
#extension GL_ARB_shader_viewport_layer_array : require

// Úloha 5: šest instancí bez geometry shaderu, instance N kreslí do stěny N.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};
layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
};

in vec2 tex_coord;
in vec3 normal;
in vec3 position;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} data;

// Texturovací souřadnice: (s, t) -> (t, s).
vec2 prohod(vec2 st) { return vec2(st.t, st.s); }

void main()
{
    data.tex_coord = prohod(tex_coord);
    data.normal_ws = mat3(normal_matrix) * normal;

    vec4 svet = model * vec4(position, 1.0);
    data.position_ws = svet.xyz;

    gl_Layer = gl_InstanceID;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * svet;
}
