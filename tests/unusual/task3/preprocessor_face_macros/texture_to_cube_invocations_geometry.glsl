#version 450 core
// Unusual case task3/preprocessor_face_macros: #if/#elif/#else on __VERSION__ and GL_core_profile,
// #undef and redefinition, __LINE__, macros naming built-ins and block members, stringless #error.

#if __VERSION__ >= 460
#  define FACES_PER_PRIMITIVE 6
#elif __VERSION__ == 450 && defined(GL_core_profile) && GL_core_profile == 1
#  define FACES_PER_PRIMITIVE (2 * 3)
#else
#  error no core profile
#endif

#define FACE gl_InvocationID
#define SRC(i) in_data[i]
#define BLOCK_MEMBERS \
    vec3 position_ws; \
    vec3 normal_ws;   \
    vec2 tex_coord;

layout(triangles, invocations = FACES_PER_PRIMITIVE) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[FACES_PER_PRIMITIVE];
    vec3 cube_center;
};

in VertexData { BLOCK_MEMBERS } in_data[];
out VertexData { BLOCK_MEMBERS } out_data;
#undef BLOCK_MEMBERS

#define COPY(i, m) out_data.m = SRC(i).m
#define VERTEX(i) gl_Layer = FACE; gl_Position = cube_projection * cube_views[FACE] * gl_in[i].gl_Position; COPY(i, position_ws); COPY(i, normal_ws); COPY(i, tex_coord); EmitVertex();

void main()
{
    const int here = __LINE__;   // 38
#if __LINE__ == 39
    VERTEX(0) VERTEX(1) VERTEX(2)
#undef VERTEX
#define VERTEX(i) ;
#endif
    VERTEX(0)
    EndPrimitive();
}
