#version 450 core
// The native anchor's pass-through geometry shader (`GS_COPY`), in the lab's interface.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in AnchorData {
    vec3 color;
    vec3 normal;
} in_data[];

flat in int vs_layer[];

out AnchorData {
    vec3 color;
    vec3 normal;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = vs_layer[i];
        out_data.color = in_data[i].color;
        out_data.normal = in_data[i].normal;
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
