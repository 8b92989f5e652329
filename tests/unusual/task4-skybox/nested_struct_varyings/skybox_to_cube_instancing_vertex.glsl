#version 450 core
// Unusual case task4-skybox/nested_struct_varyings (vertex part): the vertex shader hands the
// geometry shader structs: a loose flat struct with a nested struct (the face as an int) and an
// output block whose member is an array of structs that hold arrays.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

struct Face {
    int index;
    float scale;
};

struct Sky {
    vec3 direction;
    Face face;
};

struct Halves {
    vec2 parts[2];
};

flat out Sky sky;

out Pieces {
    Halves halves[2];
    uint checks;
} pieces;

void main()
{
    int face = gl_InstanceID;
    sky.direction = 2.0 * position;
    sky.face = Face(face, 0.5);
    pieces.halves[0].parts[0] = position.xy;
    pieces.halves[0].parts[1] = vec2(position.z, 7.0);
    Halves decoy;
    decoy.parts[0] = vec2(-3.0);
    decoy.parts[1] = vec2(-4.0);
    pieces.halves[1] = decoy;
    pieces.checks = uint(face) * 3u;
    gl_Position = (cube_projection * mat4(mat3(cube_views[face])) * vec4(position, 1.0)).xyww;
}
