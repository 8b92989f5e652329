#version 450 core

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

void main()
{
    vec3 I = normalize(fs_position - eye_position); // From the camera to the surface.
    vec3 N = normalize(fs_normal);                  // reflect() assumes N is normalised.
    vec3 R = reflect(I, N);

    final_color = vec4(mix(material_color, texture(environment_map, R).rgb, reflectivity), 1.0);
}

// Kept for later (task 5 needs it in the vertex shader, not here).
#if 0
#extension GL_ARB_shader_viewport_layer_array : require
#endif
