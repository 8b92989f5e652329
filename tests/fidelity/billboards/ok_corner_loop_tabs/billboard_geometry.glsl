#version 450 core
// Fidelity case billboards/ok_corner_loop_tabs: correct, written differently: a loop over sign arrays, indented with tabs, the rows of the view matrix read as view[i].x and view[i].y.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
	mat4 projection;
	mat4 view;
	vec3 eye_position;
};

const float half_size = 0.2;

out vec2 tex_coord;

const float sx[4] = float[4](-1.0, 1.0, -1.0, 1.0);
const float sy[4] = float[4](-1.0, -1.0, 1.0, 1.0);

void main()
{
	vec3 centre = gl_in[0].gl_Position.xyz;
	// camera right / up in world space = rows of view
	vec3 cam_right = vec3(view[0].x, view[1].x, view[2].x);
	vec3 cam_up = vec3(view[0].y, view[1].y, view[2].y);

	for (int k = 0; k < 4; k++)
	{
		vec3 pos = centre + half_size * (sx[k] * cam_right + sy[k] * cam_up);
		gl_Position = projection * (view * vec4(pos, 1.0));
		tex_coord = vec2(sx[k], sy[k]) * 0.5 + vec2(0.5);
		EmitVertex();
	}
	EndPrimitive();
}
