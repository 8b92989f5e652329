#version 450 core
#extension GL_ARB_shader_viewport_layer_array : warn
// Neobvyklý případ task5-skybox/crlf_czech_warn_extension: rozšíření zapnuté volbou „warn“ (chová se
// jako enable, jen ovladač smí varovat), konce řádků CRLF, tabulátory a dlouhé řádky s diakritikou.

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];	// +X, −X, +Y, −Y, +Z, −Z — vrstva je rovna indexu stěny
	vec3 cube_center;
};

in vec3 position;

out VertexData {
	vec3 direction;	// směr ze středu krychle, podle něj se vzorkuje obloha
} out_data;

void main()
{
	int stena = gl_InstanceID;	// šest instancí = šest stěn
	out_data.direction = position;
	gl_Layer = stena;
	gl_Position = (cube_projection * mat4(mat3(cube_views[stena])) * vec4(position, 1.0)).xyww;	// jen rotace kamery stěny, bez posunu; .xyww posadí oblohu na vzdálenou rovinu (hloubka 1,0), takže ji objekty vždy zakryjí
}
