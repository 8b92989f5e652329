#version 450 core

// Task 2: layered rendering into all six cube-map faces.
// The vertex shader (texture_to_cube_vertex.glsl) left gl_Position in WORLD space.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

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
    // TODO Task 2: At the moment the triangle is only sent to the first face (+X).
    // Emit it once for each of the six faces (18 vertices in total): for every
    // face, set gl_Layer to the face index and project the vertex with that
    // face's view matrix. Copy the vertex data unchanged, and call EndPrimitive()
    // after each face's triangle.
    for (int i = 0; i < 3; i++) {
        gl_Layer = 0;
        gl_Position = cube_projection * cube_views[0] * gl_in[i].gl_Position;

        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;

        EmitVertex();
    }
    EndPrimitive();
}
