#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require

/* Task 5, optional: the skybox as six instances without a geometry shader.
   Instance N looks through camera N; the layer is counted down from the last one. */

#define LAST_LAYER 5

layout(std140, binding = 2) uniform CubeMapData { mat4 cube_projection; mat4 cube_views[6]; vec3 cube_center; };

in vec3 position;
out VertexData { vec3 direction; } sky;

void main()
{
    mat4 spin = mat4(mat3(cube_views[gl_InstanceID]));
    gl_Position = (cube_projection * spin * vec4(position, 1.0)).xyww;

    int layer = LAST_LAYER;
    layer -= gl_InstanceID;
    gl_Layer = layer;

    sky.direction = position;
}
