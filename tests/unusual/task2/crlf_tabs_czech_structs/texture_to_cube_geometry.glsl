#version 450 core
// Neobvyklý případ task2/crlf_tabs_czech_structs: konce řádků CRLF, odsazení tabulátory, české komentáře.
// Vrcholy se nejdřív uloží do pole struktur a pak se vyšlou na všech šest stěn krychle.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];	// +X, -X, +Y, -Y, +Z, -Z; vrstva = index stěny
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

// Jeden vrchol: poloha ve světových souřadnicích (w = 1) a data, která se jen kopírují.
struct Vrchol { vec4 poloha; vec3 pozice; vec3 normala; vec2 uv; };

void main()
{
	Vrchol trojuhelnik[3];
	for (int i = 0; i < 3; i++)	trojuhelnik[i] = Vrchol(gl_in[i].gl_Position, in_data[i].position_ws, in_data[i].normal_ws, in_data[i].tex_coord);

	for (int stena = 0; stena < 6; stena++) {	// stěna = face; každá dostane vlastní kopii trojúhelníku, tj. tři vrcholy, a EndPrimitive() ji uzavře, aby se pás trojúhelníků (triangle_strip) nespojil přes dvě stěny
		for (int i = 0; i < trojuhelnik.length(); i++) {
			Vrchol v = trojuhelnik[i];
			gl_Layer = stena;
			gl_Position = cube_projection * cube_views[stena] * v.poloha;
			out_data.position_ws = v.pozice;
			out_data.normal_ws = v.normala;
			out_data.tex_coord = v.uv;
			EmitVertex();
		}
		EndPrimitive();	// konec stěny
	}
}
