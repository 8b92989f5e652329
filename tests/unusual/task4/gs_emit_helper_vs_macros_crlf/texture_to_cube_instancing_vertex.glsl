#version 450 core
// Neobvyklý případ task4/gs_emit_helper_vs_macros_crlf (vrcholová část): CRLF, tabulátory,
// makra s parametry, která se rozvinou v celé příkazy, a bez koncového odřádkování.

layout(std140, binding = 1) uniform ModelData {
	mat4 model;
	mat4 normal_matrix;
};

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];
	vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} out_data;

flat out int vs_layer;

// Zkopíruje data vrcholu do výstupního bloku (celý příkaz).
#define PREDEJ(p, n, uv) out_data.position_ws = (p).xyz; out_data.normal_ws = mat3(normal_matrix) * (n); out_data.tex_coord = (uv);
// Promítne polohu do stěny f a zapíše vrstvu.
#define PROMITNI(f, p) \
	vs_layer = (f); \
	gl_Position = cube_projection * cube_views[f] * (p);

void main()
{
	vec4 svet = model * vec4(position, 1.0);	// poloha ve světě
	PREDEJ(svet, normal, tex_coord)
	PROMITNI(gl_InstanceID, svet)
}