#version 450 core
// Unusual case task2-skybox/nameless_block_inverse_transpose: the output block without an
// instance name; the rotation as transpose(inverse(mat3(view))) (the same matrix for a
// rotation); each triangle emitted in reverse (2, 1, 0) by a while loop with break; numbers
// as 0x6, 1u, .0 and 1e0.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} vs_out[];

out VertexData {
    vec3 direction;
};

void main()
{
    for (int face = 0; face < 0x6; face += int(1u)) {
        mat3 r = transpose(inverse(mat3(cube_views[face])));
        int i = 2;
        while (i >= 0) {
            vec3 p = r * gl_in[i].gl_Position.xyz;
            vec4 c = cube_projection * vec4(p, 1e0);
            gl_Layer = face;
            gl_Position = vec4(c.xy, c.w, c.w + .0);
            direction = vs_out[i].direction;
            EmitVertex();
            if (i-- == 0) break;
        }
        EndPrimitive();
    }
}
