#version 450 core
// Fidelity case task4/ok_gs_helper_function: correct, written differently: the geometry shader emits through a helper called three times.

// Task 4 (reference solution), geometry part: copies each triangle unchanged
// and sends it to the layer chosen by the vertex shader.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data[];

flat in int vs_layer[];

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

void copy_vertex(int k)
{
    gl_Position = gl_in[k].gl_Position;
    gl_Layer = vs_layer[k];
    out_data.position_ws = in_data[k].position_ws;
    out_data.normal_ws = in_data[k].normal_ws;
    out_data.tex_coord = in_data[k].tex_coord;
    EmitVertex();
}

void main()
{
    copy_vertex(0);
    copy_vertex(1);
    copy_vertex(2);
    EndPrimitive();
}
