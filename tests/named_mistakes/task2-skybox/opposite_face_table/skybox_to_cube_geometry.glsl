#version 450 core
// Skybox into all six cube-map layers at once (task 2, optional part).
// Each face gets the rotation of a camera looked up in a small table.

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];
	vec3 cube_center;
};

in VertexData { vec3 direction; } sky_in[];
out VertexData { vec3 direction; } sky_out;

// The camera used for each layer: +X<->-X, +Y<->-Y, +Z<->-Z.
const int CAMERA_OF_LAYER[6] = int[6](1, 0, 3, 2, 5, 4);

void emitFace(int layerIndex)
{
	mat3 turn = mat3(cube_views[CAMERA_OF_LAYER[layerIndex]]);
	mat4 turn4 = mat4(turn);	// rotation only, no translation

	for (int v = 0; v < 3; v += 1)
	{
		vec4 clip = cube_projection * turn4 * gl_in[v].gl_Position;
		gl_Position = clip.xyww;	// depth = 1, the far plane
		gl_Layer = layerIndex;
		sky_out.direction = sky_in[v].direction;
		EmitVertex();
	}
	EndPrimitive();
}

void main()
{
	int n = 0;
	while (n < 6)
		emitFace(n++);
}
