#version 450 core

// Framework shader for the optional skybox parts of Tasks 2 and 3: renders the
// skybox cube into all six cube-map faces. The position is passed on untouched;
// the geometry shader applies each face's rotation and projection.

in vec3 position;

out VertexData {
    vec3 direction; // The direction used to sample the skybox cube map.
} out_data;

void main()
{
    out_data.direction = position;
    gl_Position = vec4(position, 1.0);
}
