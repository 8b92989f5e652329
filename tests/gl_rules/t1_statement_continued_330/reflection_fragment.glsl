#version 330 core
// Binding layouts are not part of GLSL 3.30; this extension adds them.
#extension GL_ARB_shading_language_420pack : require

// Úloha 1: odraz paprsku od kamery, smíchaný s barvou materiálu.

layout(std140, binding = 0) uniform CameraData {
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

void main()
{
    // Dlouhý řádek, zalomený zpětným lomítkem (a long line broken with a backslash).
    vec3 reflection = texture(environment_map, \
        reflect(normalize(fs_position - eye_position), normalize(fs_normal))).rgb;
    final_color = vec4(mix(material_color, reflection, reflectivity), 1.0);
}
