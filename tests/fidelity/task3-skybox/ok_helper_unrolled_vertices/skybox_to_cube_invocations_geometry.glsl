#version 450 core
// Fidelity case task3-skybox/ok_helper_unrolled_vertices: correct, written differently: a helper emits one vertex, called three times.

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

void emit(int face, int corner)
{
    gl_Layer = face;
    gl_Position = (cube_projection * mat4(mat3(cube_views[face])) * gl_in[corner].gl_Position).xyww;
    out_data.direction = in_data[corner].direction;
    EmitVertex();
}

void main()
{
    emit(gl_InvocationID, 0);
    emit(gl_InvocationID, 1);
    emit(gl_InvocationID, 2);
    EndPrimitive();
}
