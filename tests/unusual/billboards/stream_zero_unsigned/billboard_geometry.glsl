#version 450 core

// Billboards: each particle (a point, in WORLD space) becomes a quad that faces the
// camera, two triangles in one strip.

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
    // The camera's right and up axes in world space: the first two ROWS of the view
    // matrix's rotation (its columns are the world's axes seen from the camera).
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);
    mat4 view_projection = projection * view;

    // Bottom left, bottom right, top left, top right: the order of a triangle strip.
    tex_coord = vec2(0.0, 0.0);
    gl_Position = view_projection * vec4(centre + (-right - up) * half_size, 1.0);
    EmitStreamVertex(0u);
    tex_coord = vec2(1.0, 0.0);
    gl_Position = view_projection * vec4(centre + (right - up) * half_size, 1.0);
    EmitStreamVertex(0u);
    tex_coord = vec2(0.0, 1.0);
    gl_Position = view_projection * vec4(centre + (-right + up) * half_size, 1.0);
    EmitStreamVertex(0u);
    tex_coord = vec2(1.0, 1.0);
    gl_Position = view_projection * vec4(centre + (right + up) * half_size, 1.0);
    EmitStreamVertex(0u);
    EndStreamPrimitive(0u);
}
