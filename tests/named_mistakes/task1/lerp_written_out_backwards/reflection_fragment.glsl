#version 450 core
// Úkol 1 – mapování prostředí. Odraz paprsku od kamery podle normály,
// pak smíchání s barvou materiálu.

layout(binding = 0) uniform samplerCube environment_map;

layout(std140, binding = 0) uniform CameraData
{
	mat4 projection;
	mat4 view;
	vec3 eye_position;
};

uniform float reflectivity;	// jak moc je objekt zrcadlem
uniform vec3 material_color;

in vec3 fs_normal;	// světové souřadnice, délka libovolná
in vec3 fs_position;	// světové souřadnice

out vec4 final_color;

// Lineární interpolace ručně: váha 'w' patří druhému argumentu.
vec3 prolnuti(vec3 prvni, vec3 druhy, float w)
{
	return prvni * (1.0 - w) + druhy * w;
}

void main()
{
	vec3 normala = normalize(fs_normal);
	vec3 smer_pohledu = normalize(fs_position - eye_position);

	vec3 odrazeny = reflect(smer_pohledu, normala);
	vec3 okoli = texture(environment_map, odrazeny).rgb;

	// nejdřív okolí, potom barva materiálu
	final_color = vec4(prolnuti(okoli, material_color, reflectivity), 1.0);
}
