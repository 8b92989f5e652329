// expect-error: 16:16 gl_InvocationID exists only in geometry and tessellation-control shaders; the vertex shader wants gl_InstanceID
#version 450 core

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

flat out int vs_layer;

void main()
{
    int face = gl_InvocationID;
    vs_layer = face;
    gl_Position = cube_projection * cube_views[face] * vec4(position, 1.0);
}
