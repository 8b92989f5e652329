#version 450 core
// Unusual case task2/streams_and_pervertex: redeclared gl_PerVertex blocks, stream 0 made explicit,
// gl_in.length(), gl_PrimitiveIDIn and gl_PrimitiveID. The input block is redeclared in full: the
// framework's vertex shader keeps the implicit gl_PerVertex and Mesa links only matching blocks.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;
layout(stream = 0) out;

in gl_PerVertex {
    vec4 gl_Position;
    float gl_PointSize;
    float gl_ClipDistance[];
    float gl_CullDistance[];
} gl_in[];

out gl_PerVertex {
    vec4 gl_Position;
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

layout(stream = 0) out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void main()
{
    if (gl_PrimitiveIDIn < 0) {
        return; // never: primitive IDs count from 0
    }
    for (int face = 0; face < 6; face++) {
        for (int i = 0; i < gl_in.length(); i++) {
            gl_Layer = face;
            gl_PrimitiveID = gl_PrimitiveIDIn;
            gl_Position = cube_projection * cube_views[face] * gl_in[i].gl_Position;
            out_data.position_ws = in_data[i].position_ws;
            out_data.normal_ws = in_data[i].normal_ws;
            out_data.tex_coord = in_data[i].tex_coord;
            EmitStreamVertex(0);
        }
        EndStreamPrimitive(0);
    }
}
