#version 450 core

// Task 4 (reference solution), vertex part: the object is drawn with six
// instances, one per cube-map face, and this shader does all the work for
// every vertex in parallel. The geometry shader only sets gl_Layer.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

// The face (and layer) of this instance, read by the geometry shader.
flat out int vs_layer;

int face_g = gl_InstanceID;
void main()
{
    int face = face_g;
    vec4 position_ws = model * vec4(position, 1.0);

    out_data.position_ws = position_ws.xyz;
    out_data.normal_ws = mat3(normal_matrix) * normal;
    out_data.tex_coord = tex_coord;
    vs_layer = face;

    gl_Position = cube_projection * cube_views[face] * position_ws;
}
