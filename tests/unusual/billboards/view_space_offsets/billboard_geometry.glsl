#version 450 core
// Unusual case billboards/view_space_offsets: the centre moved into view space first and
// the corners offset there along the view space's own x and y axes (the camera's right and
// up), then projected; the same corners as right/up from the view matrix's rows, since the
// view's rotation maps those rows onto x and y.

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
    vec4 centre_vs = view * gl_in[0].gl_Position;
    const float h = 0.2;

    int i = 0;
    while (true) {
        vec2 uv = vec2(float(i & 1), float(i >> 1));
        tex_coord = uv;
        gl_Position = projection * (centre_vs + vec4((uv * 2.0 - 1.0) * h, 0.0, 0.0));
        EmitVertex();
        if (++i == 4)
            break;
    }
    EndPrimitive();
}
