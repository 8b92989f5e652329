//! What an inspected update reads back: the buffers it copies for the CPU, and the
//! [`EmissionReport`] the CPU makes of their words (in [`report_of`], which needs no GPU).

use super::super::device::Gpu;
use super::generate::{self, UNUSED};
use super::EmulatedProgram;

/// What the emulation saw the student's shaders emit; only an emulated stage can say.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct EmissionReport {
    /// Triangles per cube face, over all draws.
    pub triangles_per_layer: [u64; 6],
    /// Triangles whose layer is outside 0..5 (GL drops them).
    pub out_of_range_layers: u64,
    /// Primitives whose vertices carry different layers (only the provoking vertex counts).
    pub mixed_layer_primitives: u64,
    /// `EmitVertex()` calls past `max_vertices`, dropped as GL drops them.
    pub dropped_vertices: u64,
    /// Emitted vertices with a NaN or infinite position.
    pub non_finite_positions: u64,
    /// Geometry-shader invocations that emitted nothing.
    pub silent_invocations: u64,
    pub invocations: u64,
    /// Every emitted triangle in GL's order, provoking vertex first (for tests and tools).
    #[serde(skip)]
    pub triangles: Vec<EmittedTriangle>,
}

/// One triangle as the rasteriser receives it.
#[derive(Clone, Debug, PartialEq)]
pub struct EmittedTriangle {
    pub layer: i32,
    /// Clip-space positions, the provoking (last emitted) vertex first, then the other two
    /// in the order that keeps GL's winding.
    pub positions: [[f32; 4]; 3],
}

impl EmissionReport {
    pub fn add(&mut self, other: &EmissionReport) {
        for (a, b) in self
            .triangles_per_layer
            .iter_mut()
            .zip(other.triangles_per_layer)
        {
            *a += b;
        }
        self.out_of_range_layers += other.out_of_range_layers;
        self.mixed_layer_primitives += other.mixed_layer_primitives;
        self.dropped_vertices += other.dropped_vertices;
        self.non_finite_positions += other.non_finite_positions;
        self.silent_invocations += other.silent_invocations;
        self.invocations += other.invocations;
        self.triangles.extend(other.triangles.iter().cloned());
    }
}

/// What a read-back buffer holds.
#[derive(Clone, Copy, Debug)]
pub(super) enum ReadbackKind {
    /// A geometry shader's counts per invocation: emitted, dropped, triangles, stored.
    Counts,
    /// Primitive assembly's counts per range of primitives (the last two as above).
    GroupCounts,
    /// Triangle slots in groups of this size, of which the last counts say how many are used.
    Triangles { group_size: u32 },
    /// Each vertex's layer, as the stage before the rasteriser wrote it.
    Layers,
    /// Vertex records of this many words.
    Vertices(u32),
}

/// A buffer copied for the CPU to inspect after the submission.
pub struct Readback {
    kind: ReadbackKind,
    buffer: wgpu::Buffer,
}

impl Readback {
    /// Copies the first `size` bytes of `source` (at least 16, at most all of it) into a
    /// buffer the CPU can map after the submission.
    pub(super) fn copy(
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        kind: ReadbackKind,
        source: &wgpu::Buffer,
        size: u64,
    ) -> Readback {
        let size = size.clamp(16, source.size());
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("emulation readback"),
            size,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_buffer_to_buffer(source, 0, &buffer, 0, size);
        Readback { kind, buffer }
    }

    fn words(&self, gpu: &Gpu) -> Vec<u32> {
        let slice = self.buffer.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.wait();
        let data = slice
            .get_mapped_range()
            .expect("mapped for reading just above");
        let words = bytemuck::cast_slice(&data).to_vec();
        drop(data);
        self.buffer.unmap();
        words
    }

    /// Reads triangles, vertices and counts back and counts what matters to a student.
    pub(super) fn report(gpu: &Gpu, readbacks: &[Readback]) -> EmissionReport {
        // Each buffer is mapped in turn as the report reaches it.
        report_of(
            readbacks
                .iter()
                .map(|readback| (readback.kind, readback.words(gpu))),
        )
    }
}

impl EmulatedProgram {
    /// What an inspected update copies back for the report: the `triangles` of a chunk's
    /// `slots`, the emitted vertices' `layers`, and the vertex records the faces draw.
    pub(super) fn inspected(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        (triangles, slots): (&wgpu::Buffer, u64),
        layers: &wgpu::Buffer,
        vertex_source: &wgpu::Buffer,
    ) -> [Readback; 3] {
        let group_size = self.group_size(true) as u32;
        [
            Readback::copy(
                gpu,
                encoder,
                ReadbackKind::Triangles { group_size },
                triangles,
                slots * 16,
            ),
            Readback::copy(gpu, encoder, ReadbackKind::Layers, layers, layers.size()),
            Readback::copy(
                gpu,
                encoder,
                ReadbackKind::Vertices(self.raster_stride),
                vertex_source,
                vertex_source.size(),
            ),
        ]
    }
}

/// The report of read-back buffers' words, in the order an update copied them: per chunk,
/// the counts (a geometry shader's per invocation, or primitive assembly's per group), the
/// triangle slots, the vertices' layers and the vertex records the triangles index.
fn report_of(readbacks: impl IntoIterator<Item = (ReadbackKind, Vec<u32>)>) -> EmissionReport {
    let mut reading = Reading::default();
    for (kind, words) in readbacks {
        reading.take(kind, words);
    }
    reading.report
}

/// The report so far, and what the next read-backs of the same chunk need.
#[derive(Default)]
struct Reading {
    report: EmissionReport,
    /// The chunk's used triangle slots, until its vertex records come.
    pending_triangles: Option<Vec<u32>>,
    /// The chunk's counts, whose last word per group says how many of its slots are used.
    last_counts: Option<Vec<u32>>,
    /// Each vertex's layer, as the stage before the rasteriser wrote it.
    pending_layers: Vec<u32>,
}

impl Reading {
    fn take(&mut self, kind: ReadbackKind, words: Vec<u32>) {
        match kind {
            ReadbackKind::Counts => {
                self.report.add(&invocation_counts(&words));
                self.last_counts = Some(words);
            }
            ReadbackKind::GroupCounts => self.last_counts = Some(words),
            ReadbackKind::Layers => self.pending_layers = words,
            ReadbackKind::Triangles { group_size } => {
                let used = used_slots(words, self.last_counts.take(), group_size);
                self.pending_triangles = Some(used);
            }
            ReadbackKind::Vertices(stride) => {
                let triangles = self.pending_triangles.take().unwrap_or_default();
                add_triangles(
                    &mut self.report,
                    &triangles,
                    &self.pending_layers,
                    (&words, stride),
                );
            }
        }
    }
}

/// What a geometry shader's counts per invocation (emitted, dropped, triangles, stored) say.
fn invocation_counts(words: &[u32]) -> EmissionReport {
    let mut part = EmissionReport::default();
    for count in words.chunks_exact(4) {
        part.invocations += 1;
        part.dropped_vertices += u64::from(count[1]);
        if count[0] == 0 {
            part.silent_invocations += 1;
        }
    }
    part
}

/// Only the used slots of each group of `group_size` slots, in order: as many as the last
/// word of the group's `counts` says.
fn used_slots(words: Vec<u32>, counts: Option<Vec<u32>>, group_size: u32) -> Vec<u32> {
    match counts {
        Some(counts) if group_size > 1 || !counts.is_empty() => words
            .chunks_exact(4 * group_size as usize)
            .zip(counts.chunks_exact(4))
            .flat_map(|(slots, count)| slots[..4 * (count[3].min(group_size) as usize)].to_vec())
            .collect(),
        _ => words,
    }
}

/// Counts the `triangles` (slots of three vertex indices and a layer) into `report`, their
/// corners read from `vertices` (records of `stride` words, the position first) and
/// `layers` (one per vertex).
fn add_triangles(
    report: &mut EmissionReport,
    triangles: &[u32],
    layers: &[u32],
    (vertices, stride): (&[u32], u32),
) {
    let vertex = |index: u32| -> Option<&[u32]> {
        let start = index as usize * stride as usize;
        vertices.get(start..start + stride as usize)
    };
    for triangle in triangles.chunks_exact(4) {
        if triangle[0] == UNUSED {
            continue;
        }
        let layer = triangle[3] as i32;
        if (0..6).contains(&layer) {
            report.triangles_per_layer[layer as usize] += 1;
        } else {
            report.out_of_range_layers += 1;
        }
        let corners: Vec<&[u32]> = triangle[..3]
            .iter()
            .filter_map(|&i| vertex(i & !generate::CULLED))
            .collect();
        let corner_layers: Vec<u32> = triangle[..3]
            .iter()
            .filter_map(|&i| layers.get((i & !generate::CULLED) as usize).copied())
            .collect();
        if corner_layers.windows(2).any(|w| w[0] != w[1]) {
            report.mixed_layer_primitives += 1;
        }
        for corner in &corners {
            if corner[..4].iter().any(|&w| !f32::from_bits(w).is_finite()) {
                report.non_finite_positions += 1;
            }
        }
        if corners.len() == 3 {
            let position = |v: &[u32]| [0, 1, 2, 3].map(|i| f32::from_bits(v[i]));
            report.triangles.push(EmittedTriangle {
                layer,
                positions: [
                    position(corners[0]),
                    position(corners[1]),
                    position(corners[2]),
                ],
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Vertex records of four words, the position alone: `(x, y, 0, 1)` per vertex.
    fn records(positions: &[(f32, f32)]) -> Vec<u32> {
        positions
            .iter()
            .flat_map(|&(x, y)| [x, y, 0.0, 1.0].map(f32::to_bits))
            .collect()
    }

    /// A triangle slot: three vertex indices and a layer.
    fn slot(a: u32, b: u32, c: u32, layer: i32) -> [u32; 4] {
        [a, b, c, layer as u32]
    }

    #[test]
    fn an_assembled_chunk_counts_only_its_used_slots_per_layer() {
        // Two groups of four slots; the first uses three (one of them unused), the second
        // one. The slots past a group's count hold stale triangles that must not count.
        let stale = slot(0, 1, 2, 0);
        let slots = [
            slot(0, 1, 2, 0),
            slot(5, 3, 4 | generate::CULLED, 1),
            [UNUSED, UNUSED, UNUSED, 0],
            stale,
            slot(0, 1, 5, 7),
            stale,
            stale,
            stale,
        ];
        let group_counts = [0, 0, 0, 3, 0, 0, 0, 1];
        // Vertex 5 lies on another layer than 3 and 4, and its position is not finite.
        let layers = vec![0, 0, 0, 1, 1, 2];
        let vertices = records(&[
            (0.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (-1.0, 0.0),
            (0.0, -1.0),
            (f32::NAN, 0.0),
        ]);
        let report = report_of([
            (ReadbackKind::GroupCounts, group_counts.to_vec()),
            (ReadbackKind::Triangles { group_size: 4 }, slots.concat()),
            (ReadbackKind::Layers, layers),
            (ReadbackKind::Vertices(4), vertices),
        ]);
        assert_eq!(report.triangles_per_layer, [1, 1, 0, 0, 0, 0]);
        assert_eq!(report.out_of_range_layers, 1);
        // Vertex 5 is a corner of two triangles, each of whose other corners are on
        // another layer.
        assert_eq!(report.mixed_layer_primitives, 2);
        assert_eq!(report.non_finite_positions, 2);
        assert_eq!(report.invocations, 0);
        let emitted: Vec<i32> = report.triangles.iter().map(|t| t.layer).collect();
        assert_eq!(emitted, [0, 1, 7]);
        assert_eq!(
            report.triangles[0].positions,
            [
                [0.0, 0.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 1.0],
                [0.0, 1.0, 0.0, 1.0]
            ]
        );
        // The culled flag is not part of the index.
        assert_eq!(report.triangles[1].positions[2], [0.0, -1.0, 0.0, 1.0]);
    }

    #[test]
    fn a_geometry_chunk_reports_its_invocations_and_their_triangles() {
        // Three invocations (emitted, dropped, triangles, stored), each a group of two
        // slots: the second emits nothing, the third drops two vertices past the maximum.
        let counts = [3, 0, 1, 1, 0, 0, 0, 0, 5, 2, 2, 2];
        let slots = [
            slot(0, 1, 2, 2),
            slot(0, 0, 0, 0),
            slot(0, 0, 0, 0),
            slot(0, 0, 0, 0),
            slot(3, 4, 5, 2),
            slot(5, 4, 3, 6),
        ];
        let vertices = records(&[(0.0, 0.0); 6]);
        let first = [
            (ReadbackKind::Counts, counts.to_vec()),
            (ReadbackKind::Triangles { group_size: 2 }, slots.concat()),
            (ReadbackKind::Layers, vec![2; 6]),
            (ReadbackKind::Vertices(4), vertices),
        ];
        // A second chunk reads its own counts and triangles.
        let second = [
            (ReadbackKind::Counts, vec![1, 0, 1, 1]),
            (
                ReadbackKind::Triangles { group_size: 2 },
                [slot(0, 1, 2, 5), slot(0, 1, 2, 5)].concat(),
            ),
            (ReadbackKind::Layers, vec![5; 3]),
            (ReadbackKind::Vertices(4), records(&[(0.0, 0.0); 3])),
        ];
        let report = report_of(first.into_iter().chain(second));
        assert_eq!(report.invocations, 4);
        assert_eq!(report.silent_invocations, 1);
        assert_eq!(report.dropped_vertices, 2);
        assert_eq!(report.triangles_per_layer, [0, 0, 2, 0, 0, 1]);
        assert_eq!(report.out_of_range_layers, 1);
        assert_eq!(report.mixed_layer_primitives, 0);
        assert_eq!(report.non_finite_positions, 0);
        assert_eq!(report.triangles.len(), 4);
    }

    #[test]
    fn reports_add_up() {
        let mut total = EmissionReport {
            triangles_per_layer: [1, 0, 0, 0, 0, 2],
            invocations: 3,
            ..EmissionReport::default()
        };
        let other = EmissionReport {
            triangles_per_layer: [0, 4, 0, 0, 0, 1],
            out_of_range_layers: 1,
            invocations: 2,
            ..EmissionReport::default()
        };
        total.add(&other);
        assert_eq!(total.triangles_per_layer, [1, 4, 0, 0, 0, 3]);
        assert_eq!(total.out_of_range_layers, 1);
        assert_eq!(total.invocations, 5);
    }
}
