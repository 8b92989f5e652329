#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Unusual case task5/structs_overloads_matrices: a struct returned through an out parameter,
// overloaded helpers, matrices built by hand, a const vec3 table checked in a loop with break.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix;
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

struct WorldVertex { vec4 position; vec3 normal; };

const int FACES = 6;
const vec3 DIRS[FACES] = vec3[FACES](vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0),
                                     vec3(0, -1, 0), vec3(0, 0, 1), vec3(0, 0, -1));

mat3 linear(mat4 m) { return mat3(vec3(m[0]), vec3(m[1]), vec3(m[2])); }
vec4 apply(mat4 m, vec4 v) { return m * v; }
vec3 apply(mat3 m, vec3 v) { return m * v; }

void transform(in vec3 p, in vec3 n, out WorldVertex w)
{
    w.position = apply(model, vec4(p, 1.0));
    w.normal = apply(linear(normal_matrix), n);
}

int face_of_instance(int instance)
{
    int face = 0;
    for (int f = 0; f < DIRS.length(); f++) {
        face = f;
        if (f == instance) break;
    }
    return face;
}

void main()
{
    WorldVertex w;
    transform(position, normal, w);
    int face = face_of_instance(gl_InstanceID);

    out_data.position_ws = w.position.xyz;
    out_data.normal_ws = w.normal;
    out_data.tex_coord = tex_coord;

    mat4 view_projection = cube_projection * cube_views[face];
    gl_Layer = face;
    gl_Position = apply(view_projection, w.position);
}
