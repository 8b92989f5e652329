#version 450 core
// Unusual case task4-skybox/nameless_vs_block_w_zero (geometry part): the input block
// instance-named (a GS input block must be an array) against the VS's nameless one; the
// output block nameless too; the layer at the same location.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} from_vs[];

layout(location = 2) flat in int vs_layer[];

out VertexData {
    vec3 direction;
};

void main()
{
    int i = 0;
    do {
        gl_Layer = vs_layer[i];
        gl_Position = gl_in[i].gl_Position;
        direction = from_vs[i].direction;
        EmitVertex();
    } while (++i < gl_in.length());
    EndPrimitive();
}
