#version 450 core
#extension all : require // ať máme všechno

// Task 3, optional part (reference solution): an instanced geometry shader for
// the skybox; invocation gl_InvocationID renders into face gl_InvocationID.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} in_data[];

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    int face = gl_InvocationID;
    mat4 rotation = mat4(mat3(cube_views[face]));

    for (int i = 0; i < 3; i++) {
        gl_Layer = face;
        gl_Position = (cube_projection * rotation * gl_in[i].gl_Position).xyww;
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
