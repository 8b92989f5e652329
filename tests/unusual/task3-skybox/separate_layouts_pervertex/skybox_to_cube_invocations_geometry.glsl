#version 450 core
// Unusual case task3-skybox/separate_layouts_pervertex: separate layout declarations, both gl_PerVertex
// blocks redeclared (the input in full, as the framework's vertex shader declares it implicitly).

layout(triangles) in;
layout(invocations = 6) in;
layout(triangle_strip) out;
layout(max_vertices = 3) out;

in gl_PerVertex {
    vec4 gl_Position;
    float gl_PointSize;
    float gl_ClipDistance[];
    float gl_CullDistance[];
} gl_in[];

out gl_PerVertex {
    vec4 gl_Position;
};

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

void main()
{
    mat3 r = mat3(cube_views[gl_InvocationID]);
    for (int i = 0; i < gl_in.length(); i++) {
        gl_Layer = gl_InvocationID;
        // w = 0 drops the translation; the direction is then put on the far plane by hand.
        vec4 c = cube_projection * vec4(r * gl_in[i].gl_Position.xyz, 1.0);
        gl_Position = vec4(c.xy, c.w, c.w);
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
