#version 450 core
/* Task 2: one geometry-shader run emits the triangle into all six cube faces.
   The attributes are read up front, the faces walked with a do-while loop. */
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

layout(std140, binding = 2) uniform CubeMapData {
   mat4 cube_projection;
   mat4 cube_views[6];
   vec3 cube_center;
};

in VertexData {
   vec3 position_ws;
   vec3 normal_ws;
   vec2 tex_coord;
} tri[];

out VertexData {
   vec3 position_ws;
   vec3 normal_ws;
   vec2 tex_coord;
} v_out;

void main()
{
   // the per-vertex attributes, fetched once
   vec2 uv  = tri[0].tex_coord;
   vec3 nrm = tri[0].normal_ws;
   vec3 pos = tri[0].position_ws;

   int f = 0;
   do {
      for (int c = 0; c != 3; ++c) {
         v_out.position_ws = pos;
         v_out.normal_ws   = nrm;
         v_out.tex_coord   = uv;
         gl_Position = cube_projection * cube_views[f] * gl_in[c].gl_Position;
         gl_Layer    = f;
         EmitVertex();
      }
      EndPrimitive();
      ++f;
   } while (f < 6);
}
