#version 450 core
// Unusual case task4-skybox/nameless_vs_block_w_zero (vertex part): the output VertexData
// without an instance name (direction is a plain name here), the face view applied with
// w = 0 (the translation drops out, as with mat4(mat3(view))), the layer at a location.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
};

layout(location = 2) flat out int vs_layer;

void main()
{
    direction = position;
    vs_layer = gl_InstanceID;
    vec4 clip = cube_projection * (cube_views[gl_InstanceID] * vec4(position, 0.0));
    gl_Position = clip.xyww;
}
