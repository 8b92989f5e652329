#version 450 core

// Redeclaring the built-in output block to say only gl_Position is written.

out gl_PerVertex {
    vec4 gl_Position;
};

in vec3 position;

uniform mat4 mvp;

void main()
{
    gl_Position = mvp * vec4(position, 1.0);
}
