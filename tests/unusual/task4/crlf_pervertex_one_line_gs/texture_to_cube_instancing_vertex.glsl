#version 450 core
// Neobvyklý případ task4/crlf_pervertex_one_line_gs (vrcholová část): CRLF, tabulátory, české komentáře,
// gl_PerVertex znovu deklarovaný stejně jako v geometry shaderu.

layout(std140, binding = 1) uniform ModelData {
	mat4 model;
	mat4 normal_matrix;	// inverzní transponovaná matice modelu
};

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];
	vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out gl_PerVertex {
	vec4 gl_Position;
};

out VertexData {
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} out_data;

flat out int vs_layer;	// vrstva = číslo instance = stěna krychle

#define STENA gl_InstanceID
void main()
{
	vec4 svet = model * vec4(position, 1.0);	// poloha ve světě
	out_data.position_ws = svet.xyz;
	out_data.normal_ws = mat3(normal_matrix) * normal;
	out_data.tex_coord = tex_coord;
	vs_layer = STENA;
	gl_Position = cube_projection * cube_views[STENA] * svet;
}
