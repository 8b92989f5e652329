#version 450 core
// The native anchor's fragment shader (`FS`), in the lab's interface.

in AnchorData {
    vec3 color;
    vec3 normal;
} in_data;

out vec4 final_color;

void main()
{
    float light = max(dot(normalize(in_data.normal), normalize(vec3(1.0, 2.0, 3.0))), 0.0);
    final_color = vec4(in_data.color * (0.5 + 0.5 * light), 1.0);
}
