#version 450 core
// Environment mapping, lesson 8 task 1.
// The cube map is looked up with the reflected ray taken into the camera's frame.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;          // world -> camera
    vec3 eye_position;
};
uniform vec3 material_color;
uniform float reflectivity;
layout(binding = 0) uniform samplerCube environment_map;

in vec3 fs_position;
in vec3 fs_normal;
out vec4 final_color;

vec3 incidentRay()  { return normalize(fs_position - eye_position); }
vec3 surfaceNormal(){ return normalize(fs_normal); }

// A direction, not a point: w = 0 leaves the camera translation out.
vec3 intoCameraFrame(vec3 dirWorld)
{
    return (view * vec4(dirWorld, 0.0)).xyz;
}

void main()
{
    vec3 mirrored = reflect(incidentRay(), surfaceNormal());
    vec3 lookup = intoCameraFrame(mirrored);
    vec4 envSample = texture(environment_map, lookup);
    final_color.a = 1.0;
    final_color.rgb = mix(material_color, envSample.rgb, reflectivity);
}
