#version 450 core
// Fidelity case billboards/bug_view_columns: right = view[0].xyz, up = view[1].xyz: the view matrix's columns, not its rows.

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

    // camera axes from the view matrix
    vec3 right = view[0].xyz * half_size;
    vec3 up    = view[1].xyz * half_size;

    mat4 view_projection = projection * view;

    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(centre - right - up, 1.0);
    EmitVertex();

    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(centre + right - up, 1.0);
    EmitVertex();

    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(centre - right + up, 1.0);
    EmitVertex();

    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(centre + right + up, 1.0);
    EmitVertex();

    EndPrimitive();
}
