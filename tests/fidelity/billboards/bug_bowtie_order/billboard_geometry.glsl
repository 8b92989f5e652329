#version 450 core
// Fidelity case billboards/bug_bowtie_order: the corners are emitted around the quad (BL, BR, TR, TL): the strip's second triangle folds over the first and a wedge is missing.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

// Half the width (and height) of a particle's quad, in world units.
const float half_size = 0.2;

out vec2 tex_coord;

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);
    mat4 view_projection = projection * view;

    // go around the quad counter-clockwise
    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(centre + (-right - up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(centre + (right - up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(centre + (right + up) * half_size, 1.0);
    EmitVertex();
    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(centre + (-right + up) * half_size, 1.0);
    EmitVertex();
    EndPrimitive();
}
