#version 450 core
// Fidelity case task1/ok_helper_functions_and_lerp: correct, written differently: helper functions, inversesqrt for the normal, and the mix written as a*(1-t)+b*t.

// Task 1 (reference solution): environment mapping.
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

vec3 unit(vec3 v)
{
    return v * inversesqrt(dot(v, v));
}

vec3 blend(vec3 base, vec3 mirror, float t)
{
    return base * (1.0 - t) + mirror * t;
}

void main()
{
    vec3 normal = unit(fs_normal);
    vec3 view_ray = unit(fs_position - eye_position);
    vec3 mirrored = reflect(view_ray, normal);
    vec3 environment = texture(environment_map, mirrored).rgb;
    final_color = vec4(blend(material_color, environment, reflectivity), 1.0);
}
