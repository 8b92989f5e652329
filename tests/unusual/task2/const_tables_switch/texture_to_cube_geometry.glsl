#version 450 core
// Unusual case task2/const_tables_switch: const arrays sized by const ints, a face order table,
// switch with fall-through, do-while, a two-counter loop, break and continue.

const int N_FACES = 6;
const int N_CORNERS = 3;
const int ORDER[N_FACES] = int[N_FACES](4, 0, 2, 5, 1, 3);    // any order works
const ivec3 CORNERS = ivec3(0, 1, 2);

layout(triangles) in;
layout(triangle_strip, max_vertices = N_FACES * N_CORNERS) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[N_FACES];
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

// The view of a face, through a switch in which pairs fall through to a shared mirror test.
mat4 view_of(int face)
{
    int base = 0;
    bool odd = false;
    switch (face) {
    case 1: odd = true;
    case 0: base = 0; break;
    case 3: odd = true;
    case 2: base = 2; break;
    case 5: odd = true;
    case 4: base = 4; break;
    default: base = -100;
    }
    return cube_views[base + (odd ? 1 : 0)];
}

void main()
{
    int emitted = 0;
    for (int k = 0, guard = 99; k < ORDER.length(); k++, guard--) {
        if (guard <= 0) break;
        int face = ORDER[k];
        if (face < 0 || face >= N_FACES) continue;
        mat4 vp = cube_projection * view_of(face);
        int c = 0;
        do {
            int v = CORNERS[c];
            gl_Layer = face;
            gl_Position = vp * gl_in[v].gl_Position;
            out_data.position_ws = in_data[v].position_ws;
            out_data.normal_ws = in_data[v].normal_ws;
            out_data.tex_coord = in_data[v].tex_coord;
            EmitVertex();
            emitted++;
        } while (++c < N_CORNERS);
        EndPrimitive();
    }
}
