#version 450 core

// Task 3: an instanced geometry shader. With invocations = 6 the shader runs six
// times for every input triangle; gl_InvocationID tells each run which one it is.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    // TODO Task 3: Emit one triangle (3 vertices) into the face given by
    // gl_InvocationID: set gl_Layer, project the world-space gl_in[i].gl_Position
    // with that face's view and projection, and copy the vertex data.
    // At the moment nothing is emitted.
}
