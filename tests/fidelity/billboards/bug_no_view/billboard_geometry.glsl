#version 430 core
// Fidelity case billboards/bug_no_view: the corners are projected with projection alone, without the view matrix: the cloud is seen from the world's origin.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

const float half_size = 0.2;

out vec2 tex_coord;

void corner(vec3 centre, vec3 right, vec3 up, vec2 uv)
{
    vec3 p = centre + (2.0 * uv.x - 1.0) * half_size * right + (2.0 * uv.y - 1.0) * half_size * up;
    tex_coord = uv;
    gl_Position = projection * vec4(p, 1.0);
    EmitVertex();
}

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);

    corner(centre, right, up, vec2(0.0, 0.0));
    corner(centre, right, up, vec2(1.0, 0.0));
    corner(centre, right, up, vec2(0.0, 1.0));
    corner(centre, right, up, vec2(1.0, 1.0));
    EndPrimitive();
}
