#version 450 core
#extension GL_ARB_shader_viewport_layer_array : require
// Task 5 (optional part): skybox, six instances, the layer set in this vertex shader.
// The face camera is used as it is.

layout(std140, binding = 2) uniform CubeMapData {
	mat4 cube_projection;
	mat4 cube_views[6];
	vec3 cube_center;
};

in vec3 position;

out VertexData {
	vec3 direction;
} toFragment;

void main()
{
	int faceIndex = gl_InstanceID;
	mat4 faceCamera = cube_views[faceIndex];

	toFragment.direction = position;
	gl_Layer = faceIndex;

	vec4 clip = cube_projection * faceCamera * vec4(position, 1.0);
	gl_Position = vec4(clip.xy, clip.ww);	// z = w: on the far plane
}