#version 450 core
// Two mistakes at once: the normal taken from the position, and the mix reversed. The
// pictures are neither mistake's, so no single known mistake may be named.

layout(binding = 0) uniform samplerCube environment_map;

layout(std140, binding = 0) uniform CameraData
{
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

uniform float reflectivity;
uniform vec3 material_color;

in vec3 fs_normal;
in vec3 fs_position;

out vec4 final_color;

void main()
{
    vec3 n = normalize(fs_position);
    vec3 incident = normalize(fs_position - eye_position);
    vec3 environment = texture(environment_map, reflect(incident, n)).rgb;
    final_color = vec4(mix(environment, material_color, reflectivity), 1.0);
}
