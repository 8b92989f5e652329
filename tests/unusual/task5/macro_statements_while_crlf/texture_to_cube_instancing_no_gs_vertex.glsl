#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Neobvyklý případ task5/macro_statements_while_crlf: CRLF, tabulátory, české komentáře,
// makra s parametry rozvinutá v celé příkazy, hledání stěny cyklem while s break
// a bez koncového odřádkování.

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

// Zapíše výstupní data vrcholu (tři příkazy).
#define ZAPIS(p, n, uv) \
	out_data.position_ws = (p).xyz; \
	out_data.normal_ws = mat3(normal_matrix) * (n); \
	out_data.tex_coord = (uv);
// Vrstva a poloha ve stěně f.
#define DO_STENY(f, p) gl_Layer = (f); gl_Position = cube_projection * cube_views[f] * (p);

void main()
{
	int stena = 0;
	while (true) {	// najde stěnu této instance
		if (uint(stena) == uint(gl_InstanceID) || stena == 5)
			break;
		stena += 1;
	}
	vec4 svet = model * vec4(position, 1e0);
	ZAPIS(svet, normal, tex_coord)
	DO_STENY(stena, svet)
}