#version 450 core
// Skybox through an instanced geometry shader (task 3, optional part):
// invocation N draws the triangle into cube face N. Three calls of a helper,
// no vertex loop.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
        mat4 cube_projection;
        mat4 cube_views[6];
        vec3 cube_center;
};

in VertexData {
        vec3 direction;
} fromVs[];

out VertexData {
        vec3 direction;
} toFs;

void corner(int which, mat4 faceRotation)
{
        // sampling direction, flipped through the cube's centre
        toFs.direction = fromVs[which].direction * -1.0;
        gl_Position = (cube_projection * faceRotation * gl_in[which].gl_Position).xyww;
        gl_Layer = gl_InvocationID;
        EmitVertex();
}

void main()
{
        mat4 faceRotation = mat4(mat3(cube_views[gl_InvocationID]));
        corner(0, faceRotation);
        corner(1, faceRotation);
        corner(2, faceRotation);
        EndPrimitive();
}
