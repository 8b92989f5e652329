#version 450 core

// Task 4, optional part (reference solution), geometry part: copies each
// skybox triangle and sends it to the layer chosen by the vertex shader.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} in_data[gl_in.length()]; // velikost podle vstupního primitiva

flat in int vs_layer[];

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        gl_Layer = vs_layer[i];
        gl_Position = gl_in[i].gl_Position;
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
