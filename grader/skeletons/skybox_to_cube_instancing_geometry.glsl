#version 450 core

// Task 4, optional part, geometry part: copy each skybox triangle and send it
// to the right layer.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} in_data[];

flat in int vs_layer[];

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        // TODO Task 4 (optional): Set gl_Layer from the layer the vertex shader chose.
        gl_Position = gl_in[i].gl_Position;
        out_data.direction = in_data[i].direction;
        EmitVertex();
    }
    EndPrimitive();
}
