#version 450 core

// Task 4, optional part (reference solution), vertex part: the skybox is drawn
// with six instances, one per cube-map face.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} out_data;

// The face (and layer) of this instance, read by the geometry shader.
flat out int vs_layer;

void main()
{
    int face = gl_InstanceID;

    out_data.direction = position;
    vs_layer = face;

    // Only the rotation of the face camera matters; .xyww puts the skybox on the far plane.
    gl_Position = (cube_projection * cube_views[face] * vec4(position, 1.0)).xyww;
}
