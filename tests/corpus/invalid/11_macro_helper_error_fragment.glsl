// expect-error: 28:23 undeclared identifier 'light_dir' passed as a macro argument inside the helper diffuse_term (the macros themselves are fine; the name is light_direction)
#version 450 core

// A macro-heavy file: the helper functions are built from function-like macros.

#define SATURATE(x) clamp((x), 0.0, 1.0)
#define LAMBERT(n, l) SATURATE(dot(normalize(n), normalize(l)))
#define WRAP(x, w) (((x) + (w)) / (1.0 + (w)))
#define AMBIENT 0.2
#define SHADE(albedo, d) ((albedo) * (AMBIENT + (1.0 - AMBIENT) * (d)))

#ifdef USE_WRAP_LIGHTING
#define DIFFUSE(n, l) SATURATE(WRAP(dot(normalize(n), normalize(l)), 0.5))
#else
#define DIFFUSE(n, l) LAMBERT(n, l)
#endif

const vec3 light_direction = vec3(0.3, 1.0, 0.5);

uniform vec3 material_color;

in vec3 fs_normal;

out vec4 final_color;

float diffuse_term(vec3 n)
{
    return DIFFUSE(n, light_dir);
}

void main()
{
    final_color = vec4(SHADE(material_color, diffuse_term(fs_normal)), 1.0);
}
