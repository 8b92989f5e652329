#version 450 core
// Unusual case task1/qualifiers_everywhere: every qualifier that is legal here.

precision highp float;  // legal and ignored in desktop GLSL
precision mediump int;

// Both layout qualifiers split and reordered.
layout(binding = 0) layout(std140, column_major) uniform CameraData {
    highp mat4 projection;
    mat4 view;
    highp vec3 eye_position;
};

layout(binding = 0) uniform highp samplerCube environment_map;

uniform lowp vec3 material_color;
uniform mediump float reflectivity;

smooth in highp vec3 fs_position; // smooth is the default: the same as the vertex shader's
smooth in vec3 fs_normal;

layout(location = 0) invariant out highp vec4 final_color;

void ray(const in vec3 p, const vec3 eye, out vec3 dir)
{
    dir = normalize(p - eye);
}

void bounce(inout vec3 v, in const vec3 n)
{
    precise vec3 m = n * (2.0 * dot(n, v));
    v -= m;
}

void main()
{
    precise vec3 R;
    ray(fs_position, eye_position, R);
    const highp float one = 1.0;
    bounce(R, normalize(fs_normal));
    precise vec3 env = texture(environment_map, R).rgb;
    final_color = vec4(mix(material_color, env, reflectivity), one);
}
