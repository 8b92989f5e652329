#version 450 core
// Úloha 4 (nepovinná část), vrcholová fáze: obloha se kreslí šestkrát,
// instance N patří stěně N. Směr pro vzorkování se otočí kamerou stěny.

layout(std140, binding = 2) uniform CubeMapData
{
	mat4 cube_projection;
	mat4 cube_views[6];	// +X -X +Y -Y +Z -Z
	vec3 cube_center;
};

in vec3 position;

out VertexData
{
	vec3 direction;
} ven;

flat out int vs_layer;

void main()
{
	vs_layer = gl_InstanceID;

	// jen rotace kamery, bez posunutí
	mat3 rotace = mat3(cube_views[gl_InstanceID]);

	ven.direction = rotace * position;
	gl_Position = (cube_projection * mat4(rotace) * vec4(position, 1.0)).xyww;
}
