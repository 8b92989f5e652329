#version 450 core

// Object-like and function-like macros and conditional compilation.

#define LIGHT_COUNT 3
#define USE_GAMMA
#define SATURATE(x) clamp((x), 0.0, 1.0)
#define LAMBERT(n, l) SATURATE(dot((n), (l)))
#define SQUARE(x) ((x) * (x))

#if LIGHT_COUNT > 4
#error too many lights
#endif

uniform vec3 material_color;
uniform vec3 light_directions[LIGHT_COUNT];

in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normal);
    float light = 0.0;
    for (int i = 0; i < LIGHT_COUNT; i++) {
        light += LAMBERT(N, normalize(light_directions[i]));
    }

#ifdef USE_GAMMA
    vec3 color = pow(material_color * SATURATE(light), vec3(1.0 / 2.2));
#else
    vec3 color = material_color * SATURATE(light);
#endif

#if defined(USE_GAMMA) && LIGHT_COUNT == 3
    color *= SQUARE(0.99);
#elif LIGHT_COUNT == 2
    color *= 0.5;
#endif

#undef SQUARE
#ifndef SQUARE
    final_color = vec4(color, 1.0);
#endif
}
