// expect-error: 20:14 reflect() called with one argument; it takes two
#version 450 core

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(binding = 0) uniform samplerCube environment_map;

in vec3 fs_position;
in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 I = normalize(fs_position - eye_position);
    vec3 R = reflect(I);
    final_color = vec4(texture(environment_map, R).rgb, 1.0);
}
