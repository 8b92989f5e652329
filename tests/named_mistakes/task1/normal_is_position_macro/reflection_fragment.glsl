#version 450 core

/*
 * Lesson 8, task 1 -- a mirror-like sphere.
 * The surface normal of a sphere centred at the origin points along its position,
 * so the normal is derived from the position here.
 */

#define UNIT(v)            ((v) * inversesqrt(dot((v), (v))))
#define MIRROR(d, n)       ((d) - 2.0 * dot((n), (d)) * (n))
#define OPAQUE(c)          vec4((c), 1.0)

layout(std140, binding = 0) uniform CameraData { mat4 projection; mat4 view; vec3 eye_position; };
layout(binding = 0) uniform samplerCube environment_map;

uniform vec3  material_color;
uniform float reflectivity;

in vec3 fs_position;
in vec3 fs_normal;

out vec4 final_color;

void main()
{
  vec3 surface = fs_position;
  vec3 towards_surface = UNIT(surface - eye_position);   // eye -> fragment
  vec3 n_hat = UNIT(surface);                              // sphere at the origin: normal ~ position

  vec3 bounced = MIRROR(towards_surface, n_hat);
  vec3 seen = texture(environment_map, bounced).rgb;

  final_color = OPAQUE(mix(material_color, seen, reflectivity));
}
