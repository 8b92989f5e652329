#version 450 core
// Neobvyklý případ task4-skybox/one_line_vs_crlf_gs (geometrická část): CRLF, tabulátory,
// víceřádkové makro s pokračováním zpětným lomítkem před CRLF, české jméno makra.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
	vec3 direction;
} in_data[];

flat in int vs_layer[];

out VertexData {
	vec3 direction;
} out_data;

// Jeden vrchol: vrstva, poloha a směr pro vzorkování oblohy.
#define VRCHOL(k)	\
	gl_Layer = vs_layer[k];	\
	gl_Position = gl_in[k].gl_Position;	\
	out_data.direction = in_data[k].direction;	\
	EmitVertex();

void main()
{
	for (int k = 0; k < 3; k++) { VRCHOL(k) }
	EndPrimitive();	// konec trojúhelníku
}
