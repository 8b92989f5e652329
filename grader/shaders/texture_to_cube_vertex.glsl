#version 450 core

// Framework shader for Tasks 2 and 3: renders an object into all six cube-map
// faces at once. This shader only moves the vertex into WORLD space; the
// geometry shader applies each face's view and projection.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

// The data that stays the same on every face; the geometry shader copies it.
out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    vec4 position_ws = model * vec4(position, 1.0);

    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;

    // World space, not clip space: the geometry shader projects it per face.
    gl_Position = position_ws;
}
