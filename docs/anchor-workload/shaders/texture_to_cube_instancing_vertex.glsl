#version 450 core
// The native anchor's instancing vertex shader (`VS_INST`), in the lab's interface.

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out AnchorData {
    vec3 color;
    vec3 normal;
} out_data;

flat out int vs_layer;

void main()
{
    out_data.color = vec3(tex_coord, 0.5);
    out_data.normal = normal;
    vs_layer = gl_InstanceID;
    gl_Position = cube_projection * (cube_views[gl_InstanceID] * vec4(position, 1.0));
}
