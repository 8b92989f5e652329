#version 450 core

// Structs, const arrays, loops with break and continue, and switch.

struct Light {
    vec3 direction;
    vec3 color;
    float intensity;
};

struct Material {
    vec3 albedo;
    float shininess;
};

const int LIGHT_COUNT = 2;
const Light lights[LIGHT_COUNT] = Light[LIGHT_COUNT](
    Light(vec3(0.0, 1.0, 0.0), vec3(1.0, 0.95, 0.9), 1.0),
    Light(vec3(1.0, 0.0, 0.0), vec3(0.2, 0.3, 0.5), 0.5)
);
const float weights[3] = float[](0.25, 0.5, 0.25);

uniform int debug_mode;
uniform Material material;

in vec3 fs_normal;

out vec4 final_color;

vec3 shade(Light light, Material m, vec3 N)
{
    return m.albedo * light.color * light.intensity * max(dot(N, normalize(light.direction)), 0.0);
}

void main()
{
    vec3 N = normalize(fs_normal);
    vec3 color = vec3(0.0);

    for (int i = 0; i < LIGHT_COUNT; i++) {
        if (lights[i].intensity <= 0.0) {
            continue;
        }
        color += shade(lights[i], material, N);
    }

    float blur = 0.0;
    int k = 0;
    while (true) {
        blur += weights[k];
        k++;
        if (k >= weights.length()) {
            break;
        }
    }

    switch (debug_mode) {
    case 1:
        color = N * 0.5 + 0.5;
        break;
    case 2:
    case 3:
        color = vec3(blur);
        break;
    default:
        break;
    }

    final_color = vec4(color, 1.0);
}
