#version 450 core
// Neobvyklý případ task3/crlf_czech_streams_primitive_id: řádky končí CRLF, komentáře česky s diakritikou,
// EmitStreamVertex(0) a EndStreamPrimitive(0), gl_PrimitiveIDIn, gl_InvocationID se ověří předem.

layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];	// pořadí stěn: +X, -X, +Y, -Y, +Z, -Z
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
	// Předčasný návrat: invokací je právě šest, takže se nikdy neprovede.
	if (gl_InvocationID >= cube_views.length() || gl_PrimitiveIDIn < 0)
		return;

	const int stena = gl_InvocationID;	// const lokální proměnná z nekonstantního výrazu je v GLSL 4.20+ dovolená
	for (int i = 0; i < 3; ++i) {
		gl_Layer = stena;
		gl_PrimitiveID = gl_PrimitiveIDIn;
		gl_Position = cube_projection * cube_views[stena] * gl_in[i].gl_Position;
		out_data.position_ws = in_data[i].position_ws;
		out_data.normal_ws = in_data[i].normal_ws;
		out_data.tex_coord = in_data[i].tex_coord;
		EmitStreamVertex(0);
	}
	EndStreamPrimitive(0);
}
