#version 450 core
// Fidelity case billboards/bug_model_twice: the centre is multiplied by the model matrix again: the cloud is moved and turned twice.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
};

// Half the width (and height) of a particle's quad, in world units.
const float half_size = 0.2;

out vec2 tex_coord;

void main()
{
    // particle position in world space
    vec3 centre = (model * gl_in[0].gl_Position).xyz;
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);
    mat4 view_projection = projection * view;

    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(centre + (-right - up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(centre + (right - up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(centre + (-right + up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(centre + (right + up) * half_size, 1.0);
    EmitVertex();
    EndPrimitive();
}
