#version 450 core
// Task 3 -- an instanced geometry shader, six invocations per triangle.
// The face is worked out from the number of the incoming triangle.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} corners[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} emitted;

// Remainder after division by six, spelled out (the index is never negative).
int faceOf(int triangleNumber)
{
    int wholeRounds = triangleNumber / 6;
    return triangleNumber - wholeRounds * 6;
}

void main()
{
    int side = faceOf(gl_PrimitiveIDIn);
    int k = 0;
    while (k < 3) {
        emitted.position_ws = corners[k].position_ws;
        emitted.normal_ws = corners[k].normal_ws;
        emitted.tex_coord = corners[k].tex_coord;
        gl_Position = cube_projection * cube_views[side] * gl_in[k].gl_Position;
        gl_Layer = side;
        EmitVertex();
        k = k + 1;
    }
    EndPrimitive();
}
