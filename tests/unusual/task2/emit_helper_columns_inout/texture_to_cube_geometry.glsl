#version 450 core
// Unusual case task2/emit_helper_columns_inout: EmitVertex() and EndPrimitive() called from
// helpers; a struct of the face's data passed to them; the face's view-projection built
// column by column; an inout vertex counter and an out parameter for the clip position.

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
} in_data[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

struct Face {
    int layer;
    mat4 view_projection;
};

Face make_face(int f)
{
    Face face;
    face.layer = f;
    for (int c = 0; c < 4; c++)
        face.view_projection[c] = cube_projection * cube_views[f][c];
    return face;
}

void emit(in Face face, in int v, out vec4 clip, inout int count)
{
    clip = face.view_projection * gl_in[v].gl_Position;
    gl_Layer = face.layer;
    gl_Position = clip;
    out_data.position_ws = in_data[v].position_ws;
    out_data.normal_ws = in_data[v].normal_ws;
    out_data.tex_coord = in_data[v].tex_coord;
    EmitVertex();
    count++;
}

void finish(inout int count)
{
    EndPrimitive();
    count = 0;
}

void main()
{
    int count = 0;
    vec4 unused;
    for (int f = 0; f < 6; f++) {
        Face face = make_face(f);
        for (int v = 0; v < 3; v++)
            emit(face, v, unused, count);
        if (count == 3)
            finish(count);
    }
}
