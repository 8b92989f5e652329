#version 450 core
// Task 4, vertex stage: six instances, instance N is projected for cube face N.
// A normal is a direction, so it is carried into world space with w = 0.

layout(std140, binding = 1) uniform ModelData { mat4 model; mat4 normal_matrix; };
layout(std140, binding = 2) uniform CubeMapData { mat4 cube_projection; mat4 cube_views[6]; vec3 cube_center; };

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} result;

flat out int vs_layer;

vec4 pointToWorld(vec3 p)     { return model * vec4(p, 1.0); }
vec3 directionToWorld(vec3 d) { return (model * vec4(d, 0.0)).xyz; }

void main()
{
    vs_layer = gl_InstanceID;
    result.tex_coord = tex_coord;
    result.normal_ws = directionToWorld(normal);

    vec4 world = pointToWorld(position);
    result.position_ws = world.xyz;
    gl_Position = cube_projection * cube_views[gl_InstanceID] * world;
}
