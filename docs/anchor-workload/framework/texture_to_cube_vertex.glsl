#version 450 core
// The native anchor's vertex shader before a geometry shader (`VS_PASS`): the position in
// world space, for the geometry shader to project per face.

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
    gl_Position = vec4(position, 1.0);
}
