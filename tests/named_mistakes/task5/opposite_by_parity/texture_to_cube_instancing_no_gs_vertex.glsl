#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Task 5: six instances and no geometry shader; this vertex shader picks the layer.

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
} o;

// Even faces (+X, +Y, +Z) pair with the next one, odd faces with the previous one.
int pairedCamera(int f)
{
	return f + 1 - 2 * (f % 2);
}

void main()
{
	int layer = gl_InstanceID;
	int camera = pairedCamera(layer);

	vec4 w = model * vec4(position, 1.0);
	gl_Position = cube_projection * cube_views[camera] * w;
	gl_Layer = layer;

	o.tex_coord = tex_coord;
	o.normal_ws = mat3(normal_matrix) * normal;
	o.position_ws = w.xyz;
}
