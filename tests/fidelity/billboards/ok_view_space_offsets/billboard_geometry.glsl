#version 450 core
// Fidelity case billboards/ok_view_space_offsets: correct, written differently: the centre is taken into view space and the corners offset there along x and y, then projected.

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
    // In view space the camera's right is +x and its up is +y.
    vec4 centre_vs = view * gl_in[0].gl_Position;

    tex_coord = vec2(0.0, 0.0);
    gl_Position = projection * (centre_vs + vec4(-half_size, -half_size, 0.0, 0.0));
    EmitVertex();
    tex_coord = vec2(1.0, 0.0);
    gl_Position = projection * (centre_vs + vec4(half_size, -half_size, 0.0, 0.0));
    EmitVertex();
    tex_coord = vec2(0.0, 1.0);
    gl_Position = projection * (centre_vs + vec4(-half_size, half_size, 0.0, 0.0));
    EmitVertex();
    tex_coord = vec2(1.0, 1.0);
    gl_Position = projection * (centre_vs + vec4(half_size, half_size, 0.0, 0.0));
    EmitVertex();
    EndPrimitive();
}
