#version 450 core
// The native anchor's six-pass vertex shader (`VS_PLAIN` in
// ../shared/tools/native_gl_methods.py) in the lab's interface: a colour per vertex (here
// from the texture coordinates), the normal, and the face's camera. The anchor multiplies
// by one premultiplied matrix, this by two, so it does a little more.

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out AnchorData {
    vec3 color;
    vec3 normal;
} out_data;

void main()
{
    out_data.color = vec3(tex_coord, 0.5);
    out_data.normal = normal;
    gl_Position = projection * (view * vec4(position, 1.0));
}
