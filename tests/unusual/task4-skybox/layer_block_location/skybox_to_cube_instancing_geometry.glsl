#version 450 core
// Unusual case task4-skybox/layer_block_location (geometry part): LayerBlock at location 3 on
// both sides, a differently named instance of VertexData.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} from_vs[];

layout(location = 3) in LayerBlock {
    flat int layer;
} lb[];

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = lb[i].layer;
        gl_Position = gl_in[i].gl_Position;
        out_data.direction = from_vs[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
