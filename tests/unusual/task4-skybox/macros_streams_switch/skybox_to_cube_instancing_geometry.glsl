#version 450 core
// Unusual case task4-skybox/macros_streams_switch (geometry part): one macro per vertex,
// EmitStreamVertex(0)/EndStreamPrimitive(0) behind macros, gl_PrimitiveIDIn guard.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in VertexData {
    vec3 direction;
} in_data[];

flat in int vs_layer[];

out VertexData {
    vec3 direction;
} out_data;

#define PASS(i) gl_Layer = vs_layer[i]; gl_Position = gl_in[i].gl_Position; \
                out_data.direction = in_data[i].direction; EmitStreamVertex(0)

void main()
{
    if (gl_PrimitiveIDIn >= 0) {
        PASS(0); PASS(1); PASS(2);
        EndStreamPrimitive(0);
    }
}
