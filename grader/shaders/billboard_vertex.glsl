#version 450 core

// Framework shader for the billboards exercise: moves each particle (one point) into
// WORLD space. The geometry shader builds the particle's quad around it, facing the
// camera, and projects it.

layout(std140, binding = 1) uniform ModelData {
    mat4 model;
    mat4 normal_matrix; // The inverse transpose of the model matrix.
};

in vec3 position;

void main()
{
    // World space, not clip space: the geometry shader projects the quad's corners.
    gl_Position = model * vec4(position, 1.0);
}
