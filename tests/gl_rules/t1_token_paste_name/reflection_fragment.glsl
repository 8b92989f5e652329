#version 450 core
// Ukol 1 -- odrazy (env. mapping)

#define ALPHA 1.0
#define MAP(kind) environment_##kind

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

void main() {
  vec3 I = normalize(fs_position - eye_position);
  vec3 N = normalize(fs_normal);
  vec3 R = reflect(I, N);
  vec4 env = texture(MAP(map), R);

  final_color = vec4(mix(material_color, env.rgb, reflectivity), ALPHA);
}
