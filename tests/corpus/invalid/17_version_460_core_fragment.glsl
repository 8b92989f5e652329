// expect-error: 4:1 GLSL 4.60 needs an OpenGL 4.6 driver: the lab's Mesa llvmpipe 22.3 offers GL 4.5 and
// refuses the line ("GLSL 4.60 is not supported"). Until the grader judged by OpenGL's rules this file
// sat in the valid corpus.
#version 460 core

// GLSL 4.60 core: a loose uniform next to a uniform block and a sampler binding.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(binding = 1) uniform sampler2D object_texture;

uniform vec3 material_color;

in vec3 fs_position;
in vec2 fs_tex_coord;

out vec4 final_color;

void main()
{
    float distance_to_eye = length(fs_position - eye_position);
    float fog = clamp(distance_to_eye / 50.0, 0.0, 1.0);
    vec3 color = texture(object_texture, fs_tex_coord).rgb * material_color;
    final_color = vec4(mix(color, vec3(0.5), fog), 1.0);
}
