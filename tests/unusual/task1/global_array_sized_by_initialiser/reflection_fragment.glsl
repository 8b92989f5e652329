#version 450 core
layout(std140, binding = 0) uniform CameraData { mat4 projection; mat4 view; vec3 eye_position; };
layout(binding = 0) uniform samplerCube environment_map;
uniform vec3 material_color;
uniform float reflectivity;
in vec3 fs_position;
in vec3 fs_normal;
out vec4 final_color;
float w[] = float[](reflectivity, 1.0);
void main() { vec3 I = normalize(fs_position - eye_position); vec3 R = reflect(I, normalize(fs_normal));
  final_color = vec4(mix(material_color, texture(environment_map, R).rgb, w[0]), w[1]); }
