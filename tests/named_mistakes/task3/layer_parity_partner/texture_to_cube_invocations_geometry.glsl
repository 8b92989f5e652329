#version 450 core
// Úloha 3: instancovaný geometry shader, šest volání na trojúhelník.
// Vrstva se určuje podle sudosti čísla volání.

#define FACES 6
#define PARTNER(n) (((n) % 2 == 0) ? (n) + 1 : (n) - 1)

layout(triangles, invocations = FACES) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[FACES];
	vec3 cube_center;
};

in VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} vin[];

out VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} vout;

void main()
{
	const int id = gl_InvocationID;	// kamera = číslo volání
	int cilova_vrstva = PARTNER(gl_InvocationID);

	for (int j = 0; j < gl_in.length(); j++) {
		gl_Layer = cilova_vrstva;
		gl_Position = cube_projection * cube_views[id] * gl_in[j].gl_Position;
		vout.tex_coord = vin[j].tex_coord;
		vout.position_ws = vin[j].position_ws;
		vout.normal_ws = vin[j].normal_ws;
		EmitVertex();
	}
	EndPrimitive();
}
