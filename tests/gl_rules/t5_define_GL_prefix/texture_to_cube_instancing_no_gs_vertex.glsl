#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require

#define GL_FACE_COUNT 6

// Úloha 5: instancing bez geometry shaderu.
// Instance N se kreslí do stěny N cube mapy, vrstvu volí přímo vertex shader.

layout(std140, binding = 1) uniform ModelData {
	mat4 model;
	mat4 normal_matrix; // inverzní transpozice modelové matice
};

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6]; // +X, -X, +Y, -Y, +Z, -Z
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

void main() {
	int face = gl_InstanceID % GL_FACE_COUNT; // číslo stěny = číslo instance
	vec4 position_ws = model * vec4(position, 1.0);

	out_data.position_ws = position_ws.xyz;
	out_data.normal_ws = mat3(normal_matrix) * normal;
	out_data.tex_coord = tex_coord;

	gl_Layer = face;
	gl_Position = cube_projection * cube_views[face] * position_ws;
}
