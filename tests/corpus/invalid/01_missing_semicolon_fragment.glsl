// expect-error: 15:5 missing ';' after the declaration of N; the error is at the next token
#version 450 core

// The declaration of N has no semicolon, so the parser stops at the next token.

uniform vec3 material_color;

in vec3 fs_normal;

out vec4 final_color;

void main()
{
    vec3 N = normalize(fs_normal)
    final_color = vec4(material_color * max(N.y, 0.0), 1.0);
}
