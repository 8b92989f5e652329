#version 450 core
// Layered rendering (task 2): every incoming triangle is sent to the six layers of the
// cube map. The view-projection product is formed once, before the loops.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData
{
	mat4 cube_projection;
	mat4 cube_views[6];
	vec3 cube_center;
};

in VertexData
{
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} src[];

out VertexData
{
	vec3 position_ws;
	vec3 normal_ws;
	vec2 tex_coord;
} dst;

void main()
{
	// One camera for the whole primitive: the +X one.
	mat4 view_proj = cube_projection * cube_views[0];

	int layer = 6;
	while (layer > 0)
	{
		layer -= 1;		// layers 5, 4, ..., 0

		int corner = 0;
		while (corner < 3)
		{
			dst.tex_coord   = src[corner].tex_coord;
			dst.normal_ws   = src[corner].normal_ws;
			dst.position_ws = src[corner].position_ws;

			gl_Position = view_proj * gl_in[corner].gl_Position;
			gl_Layer = layer;
			EmitVertex();
			corner++;
		}
		EndPrimitive();
	}
}
