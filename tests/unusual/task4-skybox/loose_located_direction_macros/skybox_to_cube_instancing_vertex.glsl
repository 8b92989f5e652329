#version 450 core
// Unusual case task4-skybox/loose_located_direction_macros (vertex part): the direction
// handed to the GS as a loose varying at location 0 instead of the VertexData block, the
// layer at location 1; a function-like macro expanding to both statements.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

layout(location = 0) out vec3 sky_dir;
layout(location = 1) flat out int sky_face;

#define SEND(f, p) sky_dir = (p); sky_face = (f);

void main()
{
    SEND(gl_InstanceID, position)
    mat3 r = mat3(cube_views[gl_InstanceID]);
    gl_Position = (cube_projection * vec4(r * position, 1.0)).xyww;
}
