#version 450 core
// Task 4, optional (vertex stage): the skybox drawn as six instances.
// The rotation matrix is assembled column by column from the camera matrix.

#define PLUS_X 0

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 position;

out VertexData {
    vec3 direction;
} outv;

flat out int vs_layer;

mat4 rotationPart(mat4 m)
{
    return mat4(vec4(m[0].xyz, 0.0),
                vec4(m[1].xyz, 0.0),
                vec4(m[2].xyz, 0.0),
                vec4(0.0, 0.0, 0.0, 1.0));
}

void main()
{
    mat4 rot = rotationPart(cube_views[PLUS_X]);
    vec4 clip = cube_projection * rot * vec4(position, 1.0);

    gl_Position = vec4(clip.x, clip.y, clip.w, clip.w);
    outv.direction = position;
    vs_layer = gl_InstanceID;
}
