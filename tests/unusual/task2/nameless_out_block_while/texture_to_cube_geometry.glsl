#version 450 core
// Unusual case task2/nameless_out_block_while: the output VertexData block without an
// instance name (its members are plain names here; the framework's fragment shader names its
// block in_data), the input block as `from_vs`, the faces walked by while loops with break
// counting down from 0x5 with uints, integer/bool conversions.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} from_vs[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
};

void main()
{
    uint face = 0x5u;
    while (true) {
        int i = 0;
        while (bool(1)) {
            gl_Layer = int(face);
            gl_Position = cube_projection * cube_views[face] * gl_in[i].gl_Position;
            position_ws = from_vs[i].position_ws;
            normal_ws = from_vs[i].normal_ws;
            tex_coord = from_vs[i].tex_coord;
            EmitVertex();
            if (++i >= 3) break;
        }
        EndPrimitive();
        if (face == 0u) break;
        face -= 1u;
    }
}
