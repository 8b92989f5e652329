#version 450 core
// Unusual case task4-skybox/layer_block_location (vertex part): the layer travels in its own
// output block with a location; VertexData gets an instance name of its own.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

layout(location = 0) in vec3 position;

out VertexData {
    vec3 direction;
} vsout;

layout(location = 3) out LayerBlock {
    flat int layer;
} lb;

void main()
{
    vsout.direction = position;
    lb.layer = gl_InstanceID;
    gl_Position = (cube_projection * mat4(mat3(cube_views[lb.layer])) * vec4(position, 1.0)).xyww;
}
