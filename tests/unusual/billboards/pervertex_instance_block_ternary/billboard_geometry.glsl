#version 450 core
// Unusual case billboards/pervertex_instance_block_ternary: CameraData with an instance name
// (only this stage declares it), gl_PerVertex redeclared in full on the input and with
// gl_Position only on the output, four separate layout declarations (invocations = 1), an
// explicit smooth output, gl_in.length() and ternaries inside the emitting loop.

layout(points) in;
layout(invocations = 1) in;
layout(max_vertices = 4) out;
layout(triangle_strip) out;

in gl_PerVertex {
    vec4 gl_Position;
    float gl_PointSize;
    float gl_ClipDistance[];
    float gl_CullDistance[];
} gl_in[];

out gl_PerVertex {
    vec4 gl_Position;
};

layout(binding = 0) layout(std140) uniform CameraData {
    mat4 projection;
    mat4 view;
    vec3 eye_position;
} camera;

smooth out vec2 tex_coord;

void main()
{
    for (int p = 0; p < gl_in.length(); p++) {
        vec3 centre = gl_in[p].gl_Position.xyz;
        vec3 right = vec3(camera.view[0][0], camera.view[1][0], camera.view[2][0]);
        vec3 up = vec3(camera.view[0][1], camera.view[1][1], camera.view[2][1]);
        for (int i = 0; i < 4; i++) {
            float sx = (i == 0 || i == 2) ? -1.0 : 1.0;
            float sy = i < 2 ? -1.0 : 1.0;
            tex_coord = vec2(sx > 0.0 ? 1.0 : 0.0, (sy + 1.0) / 2.0);
            gl_Position = camera.projection * camera.view * vec4(centre + (sx * right + sy * up) * 0.2, 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
