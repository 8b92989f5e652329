#version 450 core
// Fidelity case billboards/bug_tex_coord_around: the corners are in strip order (BL, BR, TL, TR) but their texture coordinates are listed around the quad ((0,0), (1,0), (1,1), (0,1)): the top corners swap theirs.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

const float half_size = 0.2;

out vec2 tex_coord;

const vec2 offsets[4] = vec2[](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
const vec2 uvs[4] = vec2[](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(1.0, 1.0), vec2(0.0, 1.0));

void main()
{
    vec3 centre = gl_in[0].gl_Position.xyz;
    mat3 camera_to_world = transpose(mat3(view));
    vec3 right = camera_to_world[0];
    vec3 up = camera_to_world[1];

    for (int i = 0; i < 4; i++) {
        vec3 p = centre + (right * offsets[i].x + up * offsets[i].y) * half_size;
        tex_coord = uvs[i];
        gl_Position = projection * view * vec4(p, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
