#version 450 core

// Output interface blocks: one with an instance name, one without
// (its members are used directly), and one with an array instance name.

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

uniform mat4 mvp;

out VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} out_data;

out ExtraData {
    vec4 extra_color;
    float extra_weight;
};

out Corners {
    vec2 corner;
} out_corners[2];

void main()
{
    out_data.position_ws = position;
    out_data.normal_ws = normal;
    out_data.tex_coord = tex_coord;

    extra_color = vec4(normal * 0.5 + 0.5, 1.0);
    extra_weight = tex_coord.x;

    out_corners[0].corner = tex_coord;
    out_corners[1].corner = 1.0 - tex_coord;

    gl_Position = mvp * vec4(position, 1.0);
}
