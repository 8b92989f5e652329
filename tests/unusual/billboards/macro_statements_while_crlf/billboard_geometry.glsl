#version 450 core
// Neobvyklý případ billboards/macro_statements_while_crlf: konce řádků CRLF, odsazení
// tabulátory, české komentáře s diakritikou, makra s parametry, která se rozvinou v celé
// příkazy (roh čtverce i s EmitVertex()), cyklus while s break a bez koncového odřádkování.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
	mat4 projection;
	mat4 view;
	vec3 eye_position;
};

out vec2 tex_coord;

// Řádek matice pohledu: osa kamery ve světových souřadnicích.
#define RADEK(m, r) vec3((m)[0][r], (m)[1][r], (m)[2][r])
// Jeden roh: souřadnice textury, poloha a vyslání vrcholu – celý příkaz.
#define ROH(u, v) \
	tex_coord = vec2(u, v); \
	gl_Position = vp * vec4(stred + (((u) * 2.0 - 1.0) * vpravo + ((v) * 2.0 - 1.0) * nahoru) * POLOVINA, 1.0); \
	EmitVertex();
#define POLOVINA 0.2

void main()
{
	mat4 vp = projection * view;
	vec3 stred = gl_in[0].gl_Position.xyz;
	vec3 vpravo = RADEK(view, 0);
	vec3 nahoru = RADEK(view, 1);

	int krok = 0;
	while (krok < 100) {	// skončí po čtvrtém rohu
		if (krok == 0) { ROH(0.0, 0.0) }
		else if (krok == 1) { ROH(1.0, 0.0) }
		else if (krok == 2) { ROH(0.0, 1.0) }
		else { ROH(1.0, 1.0) break; }
		krok++;
	}
	EndPrimitive();	// čtverec je hotový
}