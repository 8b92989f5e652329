//! Time per stage of an update, so that a benchmark can say where the time goes (vertex
//! stage, geometry stage, compaction, rasterisation) and not only how much there is.
//!
//! Each mark submits what was recorded so far and waits for it. GPU timestamps between the
//! passes would disturb the update less, but on the CPU drivers this project runs on
//! (lavapipe, llvmpipe) a timestamp is taken when the rasteriser reaches it, which can be
//! long after the compute work before it finished: they put the geometry stage's time on
//! the vertex stage. A finished submission cannot be misattributed on any driver; what it
//! adds is one submission per stage, which a breakdown reports beside the plain timing.

use std::collections::BTreeMap;
use std::time::Instant;

use super::device::Gpu;

/// Wall time per stage of the updates recorded into one encoder.
pub struct StageClock {
    last: Instant,
    times: BTreeMap<&'static str, f64>,
}

impl StageClock {
    /// Runs whatever `encoder` holds already, so that it counts to no stage, and starts
    /// the clock.
    pub fn start(gpu: &Gpu, encoder: &mut wgpu::CommandEncoder) -> StageClock {
        Self::finish(gpu, encoder);
        StageClock {
            last: Instant::now(),
            times: BTreeMap::new(),
        }
    }

    /// Closes `stage`: runs what was recorded since the previous mark and counts its time
    /// to `stage` (summed when a stage is marked more than once, as an update in chunks
    /// passes through each stage once per chunk).
    pub fn mark(&mut self, gpu: &Gpu, encoder: &mut wgpu::CommandEncoder, stage: &'static str) {
        Self::finish(gpu, encoder);
        let now = Instant::now();
        *self.times.entry(stage).or_insert(0.0) +=
            now.duration_since(self.last).as_secs_f64() * 1000.0;
        self.last = now;
    }

    /// Milliseconds per stage.
    pub fn stage_ms(&self) -> &BTreeMap<&'static str, f64> {
        &self.times
    }

    fn finish(gpu: &Gpu, encoder: &mut wgpu::CommandEncoder) {
        let recorded = std::mem::replace(
            encoder,
            gpu.device.create_command_encoder(&Default::default()),
        );
        gpu.queue.submit([recorded.finish()]);
        gpu.wait();
    }
}
