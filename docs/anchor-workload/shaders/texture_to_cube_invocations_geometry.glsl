#version 450 core
// The native anchor's geometry shader with six invocations (`GS_INV`), in the lab's
// interface.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in AnchorData {
    vec3 color;
    vec3 normal;
} in_data[];

out AnchorData {
    vec3 color;
    vec3 normal;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = gl_InvocationID;
        out_data.color = in_data[i].color;
        out_data.normal = in_data[i].normal;
        gl_Position = cube_projection * (cube_views[gl_InvocationID] * gl_in[i].gl_Position);
        EmitVertex();
    }
    EndPrimitive();
}
