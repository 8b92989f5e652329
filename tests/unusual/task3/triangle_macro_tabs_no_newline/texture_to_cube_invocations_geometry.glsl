#version 450 core
// Unusual case task3/triangle_macro_tabs_no_newline: one function-like macro that expands to
// the whole triangle (three vertices and EndPrimitive(), a statement list with a for loop),
// another to one vertex; invocations from a macro; tab indentation; Czech comments;
// no trailing newline.

#define STENY 6
layout(triangles, invocations = STENY) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[STENY];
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

// Jeden vrchol: vrstva, poloha a kopie dat – celý příkaz.
#define VRCHOL(stena, i) { \
	gl_Layer = (stena); \
	gl_Position = cube_projection * cube_views[stena] * gl_in[i].gl_Position; \
	out_data.position_ws = in_data[i].position_ws; \
	out_data.normal_ws = in_data[i].normal_ws; \
	out_data.tex_coord = in_data[i].tex_coord; \
	EmitVertex(); }
// Celý trojúhelník jedné stěny.
#define TROJUHELNIK(stena) for (int v = 0; v < 3; ++v) VRCHOL(stena, v) EndPrimitive();

void main()
{
	int stena = gl_InvocationID;	// stěna = vrstva
	TROJUHELNIK(stena)
}