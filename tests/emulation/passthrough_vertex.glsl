#version 450 core
// Emulation feature tests: the mesh's positions straight through, and the vertex index.
in vec3 position;
out vec3 v_position;
flat out int v_index;
void main()
{
    v_position = position;
    v_index = gl_VertexID;
    gl_Position = vec4(position, 1.0);
}
