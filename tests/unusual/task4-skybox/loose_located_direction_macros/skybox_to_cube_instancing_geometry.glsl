#version 450 core
// Neobvyklý případ task4-skybox/loose_located_direction_macros (geometrická část): směr a
// stěna čtené z volných proměnných podle umístění (jiná jména než ve vrcholovém shaderu),
// zapsané do bloku VertexData; CRLF, tabulátory, české komentáře, bez koncového odřádkování.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 smer[];
layout(location = 1) flat in int stena[];

out VertexData {
	vec3 direction;
} out_data;

// Jeden vrchol i s EmitVertex() – celý příkaz.
#define VRCHOL(i) gl_Layer = stena[i]; gl_Position = gl_in[i].gl_Position; out_data.direction = smer[i]; EmitVertex();

void main()
{
	VRCHOL(0)
	VRCHOL(1)
	VRCHOL(2)
	EndPrimitive();	// hotovo
}