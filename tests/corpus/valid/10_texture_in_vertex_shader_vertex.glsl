#version 450 core

// texture() in a vertex shader is allowed in GL (level of detail 0 is used),
// here as a height map and a cube-map lookup.

layout(binding = 1) uniform sampler2D height_map;
layout(binding = 0) uniform samplerCube environment_map;

uniform mat4 mvp;
uniform float height_scale;

in vec3 position;
in vec2 tex_coord;

out vec3 fs_ambient;

void main()
{
    float height = texture(height_map, tex_coord).r;
    fs_ambient = texture(environment_map, vec3(0.0, 1.0, 0.0)).rgb
               + textureLod(environment_map, position, 2.0).rgb;
    gl_Position = mvp * vec4(position + vec3(0.0, height * height_scale, 0.0), 1.0);
}
