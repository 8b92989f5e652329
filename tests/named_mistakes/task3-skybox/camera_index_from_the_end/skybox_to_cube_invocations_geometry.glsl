#version 450 core
// Obloha instancovaným geometry shaderem (úloha 3, nepovinná část).
// Volání číslo N kreslí do vrstvy N; kamera se počítá od konce pole.

#define POCET_STEN 6
#define POSLEDNI (POCET_STEN - 1)

layout(triangles, invocations = POCET_STEN) in;
layout(triangle_strip, max_vertices = 3) out;

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[POCET_STEN];
	vec3 cube_center;
};

in VertexData { vec3 direction; } z_vs[];
out VertexData { vec3 direction; } do_fs;

void main()
{
	int vrstva = gl_InvocationID;
	int kamera = POSLEDNI - vrstva;		// 5, 4, 3, 2, 1, 0
	mat4 otoceni = mat4(mat3(cube_views[kamera]));

	int i = 0;
	while (i < 3)
	{
		do_fs.direction = z_vs[i].direction;
		gl_Layer = vrstva;
		vec4 klip = cube_projection * otoceni * gl_in[i].gl_Position;
		gl_Position = klip.xyww;	// hloubka na vzdálené rovině
		EmitVertex();
		i++;
	}
	EndPrimitive();
}
