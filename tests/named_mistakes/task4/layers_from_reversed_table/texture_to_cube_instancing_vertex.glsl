#version 450 core

// task 4 (vertex part): draw the object six times, one instance per face;
// the layer for the geometry shader comes from a lookup table

layout(std140, binding = 1) uniform ModelData
{
  mat4 model;
  mat4 normal_matrix;
};

layout(std140, binding = 2) uniform CubeMapData
{
  mat4 cube_projection;
  mat4 cube_views[6];
  vec3 cube_center;
};

in vec3 position;
in vec3 normal;
in vec2 tex_coord;

out VertexData
{
  vec3 position_ws;
  vec3 normal_ws;
  vec2 tex_coord;
} vtx;

flat out int vs_layer;

const int LAYER_TABLE[6] = int[](5, 4, 3, 2, 1, 0);

void main()
{
  int inst = gl_InstanceID;
  vec4 wpos = model * vec4(position, 1.0);

  gl_Position = cube_projection * cube_views[inst] * wpos;
  vs_layer = LAYER_TABLE[inst];

  vtx.tex_coord   = tex_coord;
  vtx.normal_ws   = mat3(normal_matrix) * normal;
  vtx.position_ws = wpos.xyz;
}
