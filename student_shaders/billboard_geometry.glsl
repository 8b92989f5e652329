#version 450 core

// Billboards: the vertex shader (billboard_vertex.glsl) left each particle's centre in
// WORLD space in gl_in[0].gl_Position. Expand it into a quad that faces the camera.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

// Half the width (and height) of a particle's quad, in world units.
const float half_size = 0.2;

out vec2 tex_coord; // (0, 0) at the quad's bottom left, (1, 1) at its top right.

void main()
{
    // TODO Billboards: at the moment each particle is a quad lying in the world's XY
    // plane, which turns edge-on when the camera looks along another axis. Build it from
    // the camera's right and up axes in world space instead (they are in the view
    // matrix), so that it always faces the camera.
    vec3 centre = gl_in[0].gl_Position.xyz;
    vec3 right = vec3(1.0, 0.0, 0.0);
    vec3 up = vec3(0.0, 1.0, 0.0);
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
