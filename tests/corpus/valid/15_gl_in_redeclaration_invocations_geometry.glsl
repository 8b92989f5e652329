#version 450 core

// Redeclared gl_in and gl_PerVertex blocks, plain (non-block) input arrays (one
// unsized, one sized) and an instanced geometry shader writing gl_Layer from
// gl_InvocationID.
// Mesa only links this after a vertex shader that redeclares its output
// gl_PerVertex block the same way (out gl_PerVertex { vec4 gl_Position; };);
// with the implicit block it reports "definitions of interface block
// `gl_PerVertex' do not match".

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

in gl_PerVertex {
    vec4 gl_Position;
} gl_in[];

out gl_PerVertex {
    vec4 gl_Position;
};

layout(std140, binding = 2) uniform CubeMapData {
    mat4 cube_projection;
    mat4 cube_views[6];
    vec3 cube_center;
};

in vec3 vs_normal[];
in vec2 vs_tex_coord[3];

out vec3 gs_normal;
out vec2 gs_tex_coord;

void main()
{
    for (int i = 0; i < gl_in.length(); i++) {
        gl_Layer = gl_InvocationID;
        gl_Position = cube_projection * cube_views[gl_InvocationID] * gl_in[i].gl_Position;
        gs_normal = vs_normal[i];
        gs_tex_coord = vs_tex_coord[i];
        EmitVertex();
    }
    EndPrimitive();
}
