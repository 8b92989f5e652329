#version 450 core

// Input interface blocks matching 06_interface_blocks_vertex.glsl: GL links
// blocks by block name, so instance names may differ between the stages.

in VertexData {
    vec3 position_ws;
    vec3 normal_ws;
    vec2 tex_coord;
} in_data;

in ExtraData {
    vec4 extra_color;
    float extra_weight;
};

in Corners {
    vec2 corner;
} in_corners[2];

out vec4 final_color;

void main()
{
    vec2 uv = mix(in_corners[0].corner, in_corners[1].corner, extra_weight);
    final_color = vec4(extra_color.rgb * normalize(in_data.normal_ws) + vec3(uv, 0.0), 1.0);
}
