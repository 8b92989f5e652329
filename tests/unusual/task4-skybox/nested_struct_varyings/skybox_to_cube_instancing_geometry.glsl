#version 450 core
// Unusual case task4-skybox/nested_struct_varyings (geometry part): reads the structs member
// by member and whole (a struct copied into a local), the layer from the nested struct.

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

struct Face {
    int index;
    float scale;
};

struct Sky {
    vec3 direction;
    Face face;
};

struct Halves {
    vec2 parts[2];
};

flat in Sky sky[];

in Pieces {
    Halves halves[2];
    uint checks;
} pieces[];

out VertexData {
    vec3 direction;
} out_data;

void main()
{
    for (int i = 0; i < 3; i++) {
        Sky s = sky[i];
        gl_Layer = pieces[i].checks == uint(s.face.index) * 3u ? s.face.index : 6;
        gl_Position = gl_in[i].gl_Position;
        Halves first = pieces[i].halves[0];
        vec3 split = vec3(first.parts[0], first.parts[1].x);
        out_data.direction = 0.5 * (s.direction * s.face.scale + split)
            + 0.0 * vec3(pieces[i].halves[1].parts[1], 0.0);
        EmitVertex();
    }
    EndPrimitive();
}
