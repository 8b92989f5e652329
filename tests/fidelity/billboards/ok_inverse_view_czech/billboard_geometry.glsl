#version 430 core
// Fidelity case billboards/ok_inverse_view_czech: correct, written differently: the camera's axes are the columns of inverse(view), Czech comments, no final EndPrimitive().

// Billboardy: z každého bodu (ve SVĚTOVÝCH souřadnicích) uděláme čtverec otočený ke kameře.

layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

layout(std140, binding = 0) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
};

// Polovina šířky čtverce ve světových jednotkách.
const float half_size = 0.2;

out vec2 tex_coord;

void main()
{
    // Střed částice.
    vec4 stred = gl_in[0].gl_Position;

    // Matice kamery (z prostoru kamery do světa): její sloupce jsou osy kamery ve světě.
    mat4 kamera = inverse(view);
    vec4 vpravo = kamera[0] * half_size; // osa x kamery (doprava)
    vec4 nahoru = kamera[1] * half_size; // osa y kamery (nahoru)

    mat4 vp = projection * view;

    // Levý dolní, pravý dolní, levý horní, pravý horní.
    tex_coord = vec2(0.0, 0.0);
    gl_Position = vp * (stred - vpravo - nahoru);
    EmitVertex();
    tex_coord = vec2(1.0, 0.0);
    gl_Position = vp * (stred + vpravo - nahoru);
    EmitVertex();
    tex_coord = vec2(0.0, 1.0);
    gl_Position = vp * (stred - vpravo + nahoru);
    EmitVertex();
    tex_coord = vec2(1.0, 1.0);
    gl_Position = vp * (stred + vpravo + nahoru);
    EmitVertex();
    // EndPrimitive() není potřeba, pás skončí s koncem main().
}
