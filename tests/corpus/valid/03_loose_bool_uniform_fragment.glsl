#version 450 core

// Loose uniforms of many types: bool, int, uint, float, vectors, mat3, mat4 and arrays.

uniform bool use_lighting;
uniform int light_count;
uniform uint frame_index;
uniform float exposure;
uniform vec3 material_color;
uniform ivec2 screen_size;
uniform mat3 color_transform;
uniform mat4 unused_but_declared;
uniform vec3 lights[4];
uniform float light_intensities[4];

in vec3 fs_position;
in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normal);
    vec3 color = material_color;

    if (use_lighting) {
        vec3 lit = vec3(0.0);
        for (int i = 0; i < light_count && i < 4; i++) {
            vec3 L = normalize(lights[i] - fs_position);
            lit += material_color * max(dot(N, L), 0.0) * light_intensities[i];
        }
        color = lit;
    }

    // A little dithering from the frame index and the pixel position.
    float noise = float((frame_index + uint(gl_FragCoord.x) + uint(screen_size.x)) % 7u) / 700.0;

    final_color = vec4(color_transform * (color * exposure) + noise, 1.0);
}
