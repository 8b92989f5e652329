#version 450 core

// Task 3 (reference solution): an instanced geometry shader.
// The shader runs six times per input triangle (invocations = 6); each
// invocation emits one triangle into the face given by gl_InvocationID.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z; the layer index equals the face index.
	vec3 cube_center;
};

in VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} in_data[];

out VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} out_data;

void main()
{
	int face = gl_InvocationID %= 6; // pro jistotu jen 0..5

	for (int i = 0; i < 3; i++) {
		gl_Layer = face;
		gl_Position = cube_projection * cube_views[face] * gl_in[i].gl_Position;

		out_data.position_ws = in_data[i].position_ws;
		out_data.normal_ws = in_data[i].normal_ws;
		out_data.tex_coord = in_data[i].tex_coord;

		EmitVertex();
	}
	EndPrimitive();
}
