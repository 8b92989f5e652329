#version 450 core
// Unusual case task2-skybox/w_zero_direction_helper: the face's full view applied to the
// direction with w = 0 (vec4(p.xyz, 0.0): the translation column drops out, as
// mat4(mat3(view)) drops it; the projection's w = 0 column then only touches z, which .xyww
// throws away); EmitVertex() from a helper with an out parameter; a struct passed in.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} in_data[];

out VertexData {
    vec3 direction;
} out_data;

struct Target {
    int layer;
    mat4 view;
};

void put_vertex(const Target t, const int i, out vec4 clip)
{
    vec4 rotated = t.view * vec4(gl_in[i].gl_Position.xyz, 0.0);
    clip = (cube_projection * rotated).xyww;
    gl_Layer = t.layer;
    gl_Position = clip;
    out_data.direction = in_data[i].direction;
    EmitVertex();
}

void main()
{
    vec4 clip[3];
    for (int face = 0; face < 6; face++) {
        Target t = Target(face, cube_views[face]);
        put_vertex(t, 0, clip[0]);
        put_vertex(t, 1, clip[1]);
        put_vertex(t, 2, clip[2]);
        EndPrimitive();
    }
}
