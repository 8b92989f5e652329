#version 450 core
// Unusual case billboards/two_triangles_end_primitive: the quad as two separate
// triangles (six vertices, EndPrimitive() after each), split along the other diagonal
// (bottom left - top right) than the reference's strip; corners picked from a const int
// table by a nested loop.

layout(points) in;
layout(triangle_strip, max_vertices = 6) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

out vec2 tex_coord;

// Corner index: bit 0 = right, bit 1 = top.
const int TRIANGLES[2][3] = int[2][3](int[3](0, 1, 3), int[3](0, 3, 2));

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    vec3 right = vec3(view[0][0], view[1][0], view[2][0]);
    vec3 up = vec3(view[0][1], view[1][1], view[2][1]);

    for (int t = 0; t < TRIANGLES.length(); t++) {
        for (int j = 0; j < TRIANGLES[t].length(); j++) {
            int corner = TRIANGLES[t][j];
            vec2 uv = vec2(corner % 2, corner / 2);
            tex_coord = uv;
            gl_Position = projection * view * vec4(centre + ((uv.x - 0.5) * right + (uv.y - 0.5) * up) * 0.4, 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
