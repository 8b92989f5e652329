#version 450 core
// Unusual case task3-skybox/rgba_swizzle_column_rotation: the rotation built as a mat3 from
// the view's first three columns, the far-plane trick written with the other swizzle sets
// (.rgaa and .stqq are .xyww), EmitVertex() in a helper with an inout parameter.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in VertexData {
    vec3 direction;
} in_data[];

out VertexData {
    vec3 direction;
} out_data;

void emit(inout vec4 clip, vec3 direction)
{
    clip = clip.rgaa;
    gl_Layer = gl_InvocationID;
    gl_Position = clip.stqq; // .stqq of (x, y, w, w) is itself
    out_data.direction = direction;
    EmitVertex();
}

void main()
{
    mat4 v = cube_views[gl_InvocationID];
    mat3 rotation = mat3(v[0].xyz, v[1].xyz, v[2].xyz);

    for (int i = 0; i < 3; i++) {
        vec4 clip = cube_projection * vec4(rotation * gl_in[i].gl_Position.xyz, 1.0);
        emit(clip, in_data[i].direction);
    }
    EndPrimitive();
}
