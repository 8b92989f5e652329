#version 450 core
layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;
layout(std140, binding = 2) uniform CubeMapData { mat4 cube_projection; mat4 cube_views[6]; vec3 cube_center; };
in VertexData { vec3 position_ws; vec3 normal_ws; vec2 tex_coord; } in_data[];
out VertexData { vec3 position_ws; vec3 normal_ws; vec2 tex_coord; } out_data;
vec4 p[3] = vec4[3](gl_in[0].gl_Position, gl_in[1].gl_Position, gl_in[2].gl_Position);
void main() {
    int face = gl_InvocationID;
    for (int i = 0; i < 3; i++) {
        gl_Layer = face;
        gl_Position = cube_projection * cube_views[face] * p[i];
        out_data.position_ws = in_data[i].position_ws;
        out_data.normal_ws = in_data[i].normal_ws;
        out_data.tex_coord = in_data[i].tex_coord;
        EmitVertex();
    }
    EndPrimitive();
}
