#version 450 core

// Obloha do krychlové mapy jedním průchodem (úloha 2, nepovinná část).
// Pro každou stěnu se vezme jen rotace její kamery (bez posunutí).

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
  mat4 cube_projection;
  mat4 cube_views[6];
  vec3 cube_center;
};

in  VertexData { vec3 direction; } obloha[];
out VertexData { vec3 direction; } smer_ven;

// Jeden vrchol stěny 's' s rotací 'R'.
#define VRCHOL(k) \
    smer_ven.direction = R * obloha[k].direction; \
    gl_Position = (cube_projection * mat4(R) * gl_in[k].gl_Position).xyww; \
    gl_Layer = s; \
    EmitVertex();

void main()
{
    // Stěny odzadu: každá má svou vrstvu, na pořadí nezáleží.
    for (int s = 5; s >= 0; --s) {
        mat3 R = mat3(cube_views[s]);
        VRCHOL(0)
        VRCHOL(1)
        VRCHOL(2)
        EndPrimitive();
    }
}
