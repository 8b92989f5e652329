#version 450 core
// Unusual case task2/emit_macro_constant_layout: the layout values are constant expressions and
// one multi-line macro expands to the whole per-vertex sequence.

const int FACES = 6;
const int CORNERS = 3;

layout(triangles) in;
layout(triangle_strip) out;
layout(max_vertices = CORNERS * FACES) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[FACES];
    vec3 cube_center;
};

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

#define COPY(member, v) out_data.member = in_data[v].member
#define CLIP(f, v) (cube_projection * cube_views[f] * gl_in[v].gl_Position)
#define EMIT(f, v)                    \
    gl_Layer = (f);                   \
    gl_Position = CLIP(f, v);         \
    COPY(position_ws, v);             \
    COPY(normal_ws, v);               \
    COPY(tex_coord, v);               \
    EmitVertex()
#define TRIANGLE(f) EMIT(f, 0); EMIT(f, 1); EMIT(f, 2); EndPrimitive()

void main()
{
    for (int face = 0; face < cube_views.length(); face++) {
        TRIANGLE(face);
    }
}
