#version 450 core
// Unusual case task2-skybox/builtin_macros_streams: macros that name built-ins and block members,
// EmitStreamVertex(0)/EndStreamPrimitive(0), gl_PrimitiveIDIn, separate layout declarations.

#define LAYER gl_Layer
#define CORNER(i) gl_in[i].gl_Position
#define DIR direction
#define ON_FAR_PLANE(p) (p).xyww
#define EMIT EmitStreamVertex(0)
#define CLOSE EndStreamPrimitive(0)
#if defined(EMIT) && defined CLOSE
#  define OK 1
#endif

layout(triangles) in;
layout(triangle_strip) out;
layout(max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 DIR;
} in_data[];

out VertexData {
    vec3 DIR;
} out_data;

void main()
{
#if OK
    int salt = gl_PrimitiveIDIn - gl_PrimitiveIDIn; // always 0
    for (int face = salt; face < 6 + salt; face++) {
        mat4 rotation = mat4(mat3(cube_views[face]));
        for (int i = 0; i < 3; i++) {
            LAYER = face;
            gl_Position = ON_FAR_PLANE(cube_projection * rotation * CORNER(i));
            out_data.DIR = in_data[i].DIR;
            EMIT;
        }
        CLOSE;
    }
#endif
}
