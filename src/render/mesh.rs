//! Procedural meshes with normals and texture coordinates: small, exact, and the same on
//! every machine, so scenes need no asset files.

use std::f32::consts::{PI, TAU};

/// One vertex as the scenes offer it to vertex shaders: `position`, `normal`, `tex_coord`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub tex_coord: [f32; 2],
}

/// The attributes a vertex shader can declare, with their offsets in [`Vertex`].
pub const ATTRIBUTES: [(&str, u64, wgpu::VertexFormat); 3] = [
    ("position", 0, wgpu::VertexFormat::Float32x3),
    ("normal", 12, wgpu::VertexFormat::Float32x3),
    ("tex_coord", 24, wgpu::VertexFormat::Float32x2),
];

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// A cloud of `count` points within `radius` of the origin, each index one point: spread
    /// over the sphere by the golden angle, at radii from 0.35 to 1 times `radius`. A
    /// formula, not a random generator, so that any renderer can rebuild it (the native
    /// check does).
    pub fn points(count: u32, radius: f32) -> Mesh {
        let mut mesh = Mesh::default();
        for i in 0..count {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / count as f32;
            let ring = (1.0 - y * y).max(0.0).sqrt();
            let phi = i as f32 * 2.399_963;
            let spread = radius * (0.35 + 0.65 * (i as f32 * 0.754_877_7).fract());
            mesh.vertices.push(Vertex {
                position: [
                    spread * ring * phi.cos(),
                    spread * y,
                    spread * ring * phi.sin(),
                ],
                normal: [0.0, 0.0, 1.0],
                tex_coord: [0.0, 0.0],
            });
            mesh.indices.push(i);
        }
        mesh
    }

    /// A UV sphere of radius 1 with `segments` around and `rings` from pole to pole.
    pub fn sphere(segments: u32, rings: u32) -> Mesh {
        let (segments, rings) = (segments.max(3), rings.max(2));
        let mut mesh = Mesh::default();
        for ring in 0..=rings {
            let v = ring as f32 / rings as f32;
            let theta = v * PI;
            for segment in 0..=segments {
                let u = segment as f32 / segments as f32;
                let phi = u * TAU;
                let normal = [
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    -theta.sin() * phi.sin(),
                ];
                mesh.vertices.push(Vertex {
                    position: normal,
                    normal,
                    tex_coord: [u, v],
                });
            }
        }
        let row = segments + 1;
        for ring in 0..rings {
            for segment in 0..segments {
                let a = ring * row + segment;
                let b = a + row;
                // Counter-clockwise seen from outside.
                mesh.indices
                    .extend_from_slice(&[a, b, a + 1, a + 1, b, b + 1]);
            }
        }
        mesh
    }

    /// A cube from -1 to 1, each face with its own normals and a full 0..1 texture square.
    pub fn cube() -> Mesh {
        let mut mesh = Mesh::default();
        let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
            ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
            ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
            ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
            ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ];
        for (normal, right, up) in faces {
            let base = mesh.vertices.len() as u32;
            for (u, v) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                let (x, y) = (u * 2.0 - 1.0, v * 2.0 - 1.0);
                let position = [
                    normal[0] + right[0] * x + up[0] * y,
                    normal[1] + right[1] * x + up[1] * y,
                    normal[2] + right[2] * x + up[2] * y,
                ];
                mesh.vertices.push(Vertex {
                    position,
                    normal,
                    tex_coord: [u, 1.0 - v],
                });
            }
            mesh.indices
                .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        mesh
    }

    /// A torus in the XZ plane: ring radius `major`, tube radius `minor`.
    pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
        let (segments, sides) = (segments.max(3), sides.max(3));
        let mut mesh = Mesh::default();
        for i in 0..=segments {
            let u = i as f32 / segments as f32;
            let phi = u * TAU;
            let (sp, cp) = phi.sin_cos();
            for j in 0..=sides {
                let v = j as f32 / sides as f32;
                let theta = v * TAU;
                let (st, ct) = theta.sin_cos();
                let normal = [ct * cp, st, -ct * sp];
                let position = [
                    (major + minor * ct) * cp,
                    minor * st,
                    -(major + minor * ct) * sp,
                ];
                mesh.vertices.push(Vertex {
                    position,
                    normal,
                    tex_coord: [u * 4.0, v],
                });
            }
        }
        let row = sides + 1;
        for i in 0..segments {
            for j in 0..sides {
                let a = i * row + j;
                let b = a + row;
                mesh.indices
                    .extend_from_slice(&[a, a + 1, b, b, a + 1, b + 1]);
            }
        }
        mesh
    }

    /// The skybox: a cube from -1 to 1 whose positions are its directions.
    pub fn skybox() -> Mesh {
        let mut mesh = Mesh::cube();
        for v in &mut mesh.vertices {
            v.normal = [-v.normal[0], -v.normal[1], -v.normal[2]];
        }
        mesh
    }

    /// A sphere with about `triangles` triangles, for the benchmark's big scenes.
    pub fn sphere_with_triangles(triangles: u32) -> Mesh {
        // A UV sphere has 2 * segments * rings triangles; segments = 2 * rings.
        let rings = ((triangles as f32 / 4.0).sqrt().round() as u32).max(2);
        Mesh::sphere(rings * 2, rings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(mesh: &Mesh) {
        assert_eq!(mesh.indices.len() % 3, 0);
        assert!(mesh
            .indices
            .iter()
            .all(|&i| (i as usize) < mesh.vertices.len()));
        for v in &mesh.vertices {
            let n = v.normal;
            let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((length - 1.0).abs() < 1e-4, "normal {n:?}");
        }
    }

    #[test]
    fn meshes_are_well_formed() {
        check(&Mesh::sphere(16, 8));
        check(&Mesh::cube());
        check(&Mesh::torus(1.0, 0.3, 24, 12));
        check(&Mesh::skybox());
        assert_eq!(Mesh::cube().triangle_count(), 12);
        let big = Mesh::sphere_with_triangles(20_000);
        assert!((big.triangle_count() as f32 - 20_000.0).abs() < 1_000.0);
    }

    #[test]
    fn sphere_triangles_face_outwards() {
        let mesh = Mesh::sphere(12, 6);
        for t in mesh.indices.chunks(3) {
            let [a, b, c] =
                [0, 1, 2].map(|i| glam::Vec3::from(mesh.vertices[t[i] as usize].position));
            let normal = (b - a).cross(c - a);
            if normal.length() > 1e-6 {
                assert!(normal.dot(a + b + c) > 0.0, "inward triangle {t:?}");
            }
        }
    }
}
