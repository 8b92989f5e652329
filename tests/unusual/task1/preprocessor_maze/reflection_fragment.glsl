#version 450 core
#pragma optimize(off)
#pragma debug(on)
// Unusual case task1/preprocessor_maze: the preprocessor does most of the work.
// Komentář v češtině: odražený paprsek míří do krychlové mapy (žluťoučký kůň úpěl ďábelské ódy).

#if !defined(GL_core_profile) || __VERSION__ < 450
#error "needs a 4.50 core context"
#elif __LINE__ > 1000
#error "impossible"
#else
#define HAVE_CORE 1
#endif

#define CAMERA_BLOCK(name) layout(std140, binding = 0) uniform name { \
    mat4 projection;                                                  \
    mat4 view;                                                        \
    vec3 eye_position;                                                \
}
CAMERA_BLOCK(CameraData);
#undef CAMERA_BLOCK

#define SAMPLER environment_map
layout(binding = 0) uniform samplerCube SAMPLER;

uniform vec3 material_color;
uniform float reflectivity;

#define IN in vec3
IN fs_position;
IN fs_normal;
#undef IN

out vec4 final_color;

#define NORM(v) normalize(v)
#define INCIDENT NORM(fs_position - eye_position)
#define MIRROR(i, n) reflect((i), (n))
#ifdef MIRROR
#  define LOOKUP(d) texture(SAMPLER, d).rgb
#else
#  define LOOKUP(d) vec3(1, 0, 1)
#endif
#define BLEND(a, b, t) mix(a, b, t)
#define ALPHA (__LINE__ > 0 ? 1.0 : 0.0)

#line 500
void main()
{
#if HAVE_CORE && (__LINE__ == 502)
    vec3 R = MIRROR(INCIDENT, NORM(fs_normal));
#else
    vec3 R = vec3(0.0);
#endif
    final_color = vec4(BLEND(material_color, LOOKUP(R), reflectivity), ALPHA);
}
