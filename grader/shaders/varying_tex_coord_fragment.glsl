#version 450 core

// Framework shader of the varying checks (Tasks 2 to 5): draws the tex_coord the student's
// stages pass on as a colour, so it is graded even where the lit picture hides it.
// The meshes' texture coordinates lie in 0..4 (the torus wraps its texture four times).
// Clamped to 0..1, as the goldens store it.

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data;

out vec4 final_color;

void main()
{
    final_color = vec4(clamp(vec3(in_data.tex_coord * 0.25, 0.0), 0.0, 1.0), 1.0);
}
