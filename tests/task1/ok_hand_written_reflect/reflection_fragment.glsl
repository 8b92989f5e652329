#version 450 core

// Task 1 test shader (ok_hand_written_reflect): Correct, written differently: the reflection formula by hand.
// The camera ray is reflected about the surface normal and the reflected ray
// looks up the dynamic cube map. The reflection is mixed with the object's colour.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(binding = 0) uniform samplerCube environment_map;

uniform vec3 material_color;
uniform float reflectivity; // 0.0 = only material_color, 1.0 = a perfect mirror.

in vec3 fs_position; // World space.
in vec3 fs_normal;   // World space, not normalised.

out vec4 final_color;

void main()
{
    vec3 incident = normalize(fs_position - eye_position);
    vec3 normal = normalize(fs_normal);
    vec3 reflected = incident - 2.0 * dot(normal, incident) * normal;
    vec3 environment = texture(environment_map, reflected).rgb;
    final_color = vec4(material_color * (1.0 - reflectivity) + environment * reflectivity, 1.0);
}
