#version 450 core

// Task 4, optional part, vertex part: the skybox drawn with six instances,
// one per cube-map face.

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
    out_data.direction = position;

    // TODO Task 4 (optional): Use gl_InstanceID as the face index: store it in
    // vs_layer and rotate with that face's view matrix. At the moment every
    // instance uses face 0.
    vs_layer = 0;
    gl_Position = (cube_projection * mat4(mat3(cube_views[0])) * vec4(position, 1.0)).xyww;
}
