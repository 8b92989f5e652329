#version 450 core

// Úloha 1: environment mapping (odraz okolí).
// Paprsek z kamery odrazíme podle normály a podíváme se do cube mapy.

layout(std140, binding = 0) uniform CameraData {
	mat4 projection;
	mat4 view;
	vec3 eye_position;
};

layout(binding = 0) uniform samplerCube environment_map;

uniform vec3 material_color;
uniform float reflectivity; // 0 = jen barva objektu, 1 = dokonalé zrcadlo

in vec3 fs_position; // světové souřadnice
in vec3 fs_normal;   // pozor, není normalizovaná!

out vec4 final_color;

#define MIRROR (I, N) reflect(I, N)

void main() {
	vec3 I = normalize(fs_position - eye_position); // od kamery k povrchu
	vec3 N = normalize(fs_normal);
	vec3 R = MIRROR(I, N);

	vec3 env = texture(environment_map, R).rgb;
	final_color = vec4(mix(material_color, env, reflectivity), 1.0);
}
