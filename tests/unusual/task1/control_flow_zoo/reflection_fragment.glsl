#version 450 core
// Unusual case task1/control_flow_zoo: structs, const arrays, switch fall-through, do-while,
// two-counter for, overloading, out parameters and an early return from main.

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

struct Ray { vec3 origin; vec3 dir; };
struct Hit { Ray incoming; vec3 normal; };

const int AXES = 3;
const float UNIT[AXES] = float[AXES](1.0, 1.0, 1.0);

vec3 unit(vec3 v) { return v * inversesqrt(dot(v, v)); }
Ray unit(Ray r) { return Ray(r.origin, unit(r.dir)); }

void reflect_ray(Hit h, out Ray r)
{
    r.origin = h.incoming.origin;
    r.dir = h.incoming.dir;
    // component by component, two counters in one loop
    for (int i = 0, j = AXES - 1; i < AXES; ++i, --j) {
        float d = dot(h.normal, h.incoming.dir);
        r.dir[i] = h.incoming.dir[i] - 2.0 * d * h.normal[i] * UNIT[j];
    }
}

void main()
{
    Hit hits[2];
    hits[0] = Hit(unit(Ray(fs_position, fs_position - eye_position)), unit(fs_normal));
    hits[1] = hits[0];

    final_color = vec4(material_color, 1.0);
    if (reflectivity == 0.0) {
        return; // early return: the colour is already written
    }

    Ray r;
    int step = 0;
    do {
        if (step == 1) { step++; continue; }
        reflect_ray(hits[step], r);
        step++;
    } while (step < hits.length());

    float t = 0.0;
    switch (int(reflectivity > 0.0) + int(reflectivity > 1.0)) {
    case 2:
        t = 1.0;
        break;
    case 0: // falls through on purpose
    case 1:
        t = reflectivity;
    default:
        break;
    }
    final_color.rgb = mix(final_color.rgb, texture(environment_map, r.dir).rgb, t);
}
