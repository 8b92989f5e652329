#version 450 core
// Unusual case task3-skybox/tabs_long_lines_comma_ternary: tab indentation, very long lines, comma operators and ternaries.
layout(triangles, invocations = 6) in; layout(triangle_strip, max_vertices = 3) out; layout(std140, binding = 2) uniform CubeMapData { mat4 cube_projection; mat4 cube_views[6]; vec3 cube_center; }; in VertexData { vec3 direction; } in_data[]; out VertexData { vec3 direction; } out_data;

void main()
{
	int face = gl_InvocationID < 0 ? 0 : gl_InvocationID > 5 ? 5 : gl_InvocationID;	// a chained ternary clamp, always gl_InvocationID itself because there are exactly six invocations of every input triangle
	for (int i = 0, j = 0; i < 3; i++, j = i)	gl_Layer = face, gl_Position = (cube_projection * (true ? mat4(mat3(cube_views[face])) : mat4(1.0)) * gl_in[j].gl_Position).xyww, out_data.direction = in_data[j].direction, EmitVertex();
	EndPrimitive();
}
