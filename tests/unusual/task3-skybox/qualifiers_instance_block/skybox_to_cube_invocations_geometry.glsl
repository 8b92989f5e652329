#version 450 core
// Unusual case task3-skybox/qualifiers_instance_block: precision, precise, invariant, an
// instance-named uniform block, explicit smooth outputs, const/in/out parameters.

precision highp float;
precision highp int;

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2, column_major) uniform CubeMapData {
    highp mat4 cube_projection;
    highp mat4 cube_views[6];
    mediump vec3 cube_center;
} cm;

in VertexData {
    highp vec3 direction;
} in_data[];

out VertexData {
    smooth highp vec3 direction;
} out_data;

out gl_PerVertex {
    invariant vec4 gl_Position;
};

void far_plane(const in mat4 m, in vec4 p, out vec4 clip)
{
    precise vec4 c = m * p;
    clip = c.xyww;
}

void main()
{
    const mediump int face = gl_InvocationID;
    precise mat4 m = cm.cube_projection * mat4(mat3(cm.cube_views[face]));
    for (lowp int i = 0; i < 3; i++) {
        gl_Layer = face;
        far_plane(m, gl_in[i].gl_Position, gl_Position);
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
