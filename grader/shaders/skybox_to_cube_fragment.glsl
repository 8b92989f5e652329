#version 450 core

// Framework shader for the optional skybox parts of Tasks 2 to 5: samples the
// skybox cube map in the interpolated direction.

layout(binding = 2) uniform samplerCube skybox_texture;

in VertexData {
    vec3 direction;
} in_data;

out vec4 final_color;

void main()
{
    final_color = vec4(texture(skybox_texture, in_data.direction).rgb, 1.0);
}
