#version 450 core
// Unusual case task4/noperspective_instance_blocks (geometry part): the same qualifiers on the
// input block, smooth (the default, written out) on the output block.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    noperspective vec3 position_ws;
    noperspective vec3 normal_ws;
    centroid vec2 tex_coord;
} from_vs[];

flat in highp int vs_layer[];

out VertexData {
    smooth vec3 position_ws;
    smooth vec3 normal_ws;
    smooth vec2 tex_coord;
} to_fs;

invariant gl_Position;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = vs_layer[0];      // the three vertices share one instance
        gl_Position = gl_in[i].gl_Position;
        to_fs.position_ws = from_vs[i].position_ws;
        to_fs.normal_ws = from_vs[i].normal_ws;
        to_fs.tex_coord = from_vs[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
