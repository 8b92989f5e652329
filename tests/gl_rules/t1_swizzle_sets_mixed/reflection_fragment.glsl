#version 450 core

// Task 1 - environment mapping

layout(std140, binding = 0) uniform CameraData
{
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(binding = 0) uniform samplerCube environment_map;

uniform vec3 material_color;
uniform float reflectivity;

in vec3 fs_position;
in vec3 fs_normal;

out vec4 final_color;

// Odražený paprsek (směr od oka k povrchu, zrcadlený podle normály).
vec3 reflected_ray(vec3 position, vec3 normal)
{
    vec3 I = normalize(position - eye_position);
    vec3 N = normalize(normal);
    return reflect(I, N);
}

void main()
{
    vec3 R = reflected_ray(fs_position, fs_normal);
    vec3 reflection = texture(environment_map, R).rgz; // barva odrazu
    final_color = vec4(mix(material_color, reflection, reflectivity), 1.0);
}
