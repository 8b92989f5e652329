#version 450 core
// Fidelity case billboards/bug_world_plane_loop: a loop over the corners adds vec3(corner * half_size, 0.0): the quads lie in the world's XY plane.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

const float half_size = 0.2;

out vec2 tex_coord;

// corners of the quad in "quad units", strip order BL BR TL TR
const vec2 corners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    mat4 vp = projection * view;

    for (int i = 0; i < 4; ++i) {
        // offset the corner around the centre
        vec3 corner_ws = centre + vec3(corners[i] * half_size, 0.0);
        tex_coord = corners[i] * 0.5 + 0.5;
        gl_Position = vp * vec4(corner_ws, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
