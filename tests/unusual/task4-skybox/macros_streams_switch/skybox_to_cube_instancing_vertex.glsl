#version 450 core
// Unusual case task4-skybox/macros_streams_switch (vertex part): the face matrix picked by a
// switch over gl_InstanceID, a function-like macro for the far-plane trick, #ifdef/#undef.

#define FAR_PLANE(clip) (clip).xyww
#define INSTANCE gl_InstanceID
#ifndef FACES
#  define FACES 6
#endif

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[FACES];
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} out_data;

flat out int vs_layer;

mat4 face_view(int face)
{
    mat4 v = mat4(1.0);
    switch (face) {
    case 0: v = cube_views[0]; break;
    case 1: v = cube_views[1]; break;
    case 2:
    case 3: v = cube_views[face]; break;   // two labels, one body
    default: v = cube_views[face];
    }
    return v;
}

void main()
{
    out_data.direction = position;
    vs_layer = INSTANCE;
    gl_Position = FAR_PLANE(cube_projection * mat4(mat3(face_view(INSTANCE))) * vec4(position, 1.0));
}
#undef FAR_PLANE
#undef INSTANCE
