#version 450 core

// Task 4 (reference solution), geometry part: copies each triangle unchanged
// and sends it to the layer chosen by the vertex shader.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} in_data[];

flat in int vs_layer[];

out VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} out_data;

void main()
{
	for (int i = 0; i < 3; i++) {
		// All three vertices come from the same instance, so they share one layer.
		gl_Layer = vs_layer; // všechny tři vrcholy mají stejnou vrstvu
		gl_Position = gl_in[i].gl_Position;

		out_data.position_ws = in_data[i].position_ws;
		out_data.normal_ws = in_data[i].normal_ws;
		out_data.tex_coord = in_data[i].tex_coord;

		EmitVertex();
	}
	EndPrimitive();
}
