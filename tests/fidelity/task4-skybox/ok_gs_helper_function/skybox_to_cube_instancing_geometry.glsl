#version 450 core
// Fidelity case task4-skybox/ok_gs_helper_function: correct, written differently: the geometry shader emits through a helper, with a while loop.

// Task 4, optional part (reference solution), geometry part: copies each
// skybox triangle and sends it to the layer chosen by the vertex shader.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} in_data[];

flat in int vs_layer[];

out VertexData {
    vec3 direction;
} out_data;

void copy_vertex(int k)
{
    gl_Layer = vs_layer[k];
    gl_Position = gl_in[k].gl_Position;
    out_data.direction = in_data[k].direction;
    EmitVertex();
}

void main()
{
    int k = 0;
    while (k < 3) {
        copy_vertex(k);
        k++;
    }
    EndPrimitive();
}
