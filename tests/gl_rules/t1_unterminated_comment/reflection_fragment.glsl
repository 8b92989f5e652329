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

void main() {
	vec3 I = normalize(fs_position - eye_position); // od kamery k povrchu
	vec3 N = normalize(fs_normal);
	vec3 R = reflect(I, N);

	vec3 env = texture(environment_map, R).rgb;
	final_color = vec4(mix(material_color, env, reflectivity), 1.0);
}

/* TODO: Fresnelův člen (Schlickova aproximace)
   float F = F0 + (1.0 - F0) * pow(1.0 - dot(-I, N), 5.0);
