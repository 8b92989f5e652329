#version 450 core

// Framework shader of the varying checks (the skybox parts of Tasks 2 to 5): draws the
// direction the student's stages pass on as a colour. Normalised, as a cube-map lookup
// uses it (a direction's length changes nothing sampled); clamped to 0..1, as the goldens
// store it.

in VertexData {
    vec3 direction;
} in_data;

out vec4 final_color;

void main()
{
    final_color = vec4(clamp(normalize(in_data.direction) * 0.5 + 0.5, 0.0, 1.0), 1.0);
}
