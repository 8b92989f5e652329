#version 450 core

// Framework shader of the varying checks (Tasks 2 to 5): draws the normal_ws the student's
// stages pass on as a colour, so it is graded even where the lit picture hides it.
// Normalised, as texture_to_cube_fragment.glsl uses it: a normal's length changes nothing.
// Clamped to 0..1, as the goldens store it.

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data;

out vec4 final_color;

void main()
{
    final_color = vec4(clamp(normalize(in_data.normal_ws) * 0.5 + 0.5, 0.0, 1.0), 1.0);
}
