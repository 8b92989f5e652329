#version 450 core
// Unusual case billboards/inverse_transpose_axes: the camera's axes as columns of
// transpose(mat3(view)) and of inverse(view) (the camera-to-world matrix; the view's
// rotation is orthonormal, so both give the rows of the view matrix), averaged; the
// view-projection built column by column.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

out vec2 tex_coord;

void main()
{
    mat3 to_world = transpose(mat3(view));
    mat4 camera_to_world = inverse(view);
    vec3 right = 0.5 * (to_world[0] + camera_to_world[0].xyz);
    vec3 up = 0.5 * (to_world[1] + vec3(camera_to_world[1]));

    mat4 vp;
    for (int col = 0; col < 4; ++col)
        vp[col] = projection * view[col];

    vec3 centre = gl_in[0].gl_Position.xyz;
    vec3 corner_right = right * 0.2;
    vec3 corner_up = up * 0.2;

    tex_coord = vec2(0, 0); gl_Position = vp * vec4(centre - corner_right - corner_up, 1); EmitVertex();
    tex_coord = vec2(1, 0); gl_Position = vp * vec4(centre + corner_right - corner_up, 1); EmitVertex();
    tex_coord = vec2(0, 1); gl_Position = vp * vec4(centre - corner_right + corner_up, 1); EmitVertex();
    tex_coord = vec2(1, 1); gl_Position = vp * vec4(centre + corner_right + corner_up, 1); EmitVertex();
    EndPrimitive();
}
