#version 450 core
// The native anchor's vertex shader that writes gl_Layer (`VS_LAYER`), in the lab's
// interface.
#extension GL_ARB_shader_viewport_layer_array : require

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

void main()
{
    out_data.color = vec3(tex_coord, 0.5);
    out_data.normal = normal;
    gl_Layer = gl_InstanceID;
    gl_Position = cube_projection * (cube_views[gl_InstanceID] * vec4(position, 1.0));
}
