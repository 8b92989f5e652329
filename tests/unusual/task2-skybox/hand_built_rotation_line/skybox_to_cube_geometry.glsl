#version 450 core
#pragma optimize(off)
// Unusual case task2-skybox/hand_built_rotation_line: the rotation matrix is built column by
// column, the far-plane trick is written through left-hand swizzles, max_vertices uses gl_in.length().

layout(triangles) in;
layout(triangle_strip, max_vertices = gl_in.length() * 6) out;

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

#line 1000
mat4 rotation_only(in mat4 v)
{
    mat4 r;
    r[0] = vec4(v[0].xyz, 0.0);
    r[1] = vec4(v[1].xyz, 0.0);
    r[2].xyzw = vec4(v[2].xyz, 0.0);
    r[3] = vec4(0.0, 0.0, 0.0, 1.0);
    return r;
}
#line 2000
void main()
{
    for (int face = 0; face < 6; face++) {
        mat4 pr = cube_projection * rotation_only(cube_views[face]);
        for (int i = 0; i < 3; i++) {
            vec4 c = pr * gl_in[i].gl_Position;
            gl_Layer = face;
            gl_Position.xyw = c.xyw;
            gl_Position.z = c.w;       // on the far plane
            out_data.direction.zyx = in_data[i].direction.zyx;
            EmitVertex();
        }
        EndPrimitive();
    }
}
