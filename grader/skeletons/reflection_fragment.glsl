#version 450 core

// Task 1: environment mapping.
// The dynamic cube map of the surroundings is bound as environment_map.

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
    // TODO Task 1: Compute the camera ray from eye_position to fs_position and
    // reflect it about the normal with reflect(). Remember that reflect()
    // assumes a normalised normal. Look the reflected ray up in environment_map
    // and mix the result with material_color, using reflectivity as the weight.
    final_color = vec4(material_color, 1.0);
}
