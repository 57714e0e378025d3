//! The sample bench's ratio (`paper/mod.rs`), timed in alternation (`interleave/mod.rs`):
//! blocks of three walks along the trajectory, the step's and then the yardstick's.
//!
//! `cargo bench -p coarm-carry --bench sample_interleaved [-- ROUNDS]` (default 200).

mod interleave;
mod paper;

use std::hint::black_box;

fn main() {
    let rounds = interleave::rounds(200);
    let paper = paper::Paper::load();
    let mut run = paper.run();
    let mut buffers = paper.yardstick_buffers();
    let block = 3 * paper.states.len();
    let (mut ks, mut ky) = (0, 0);
    let times = interleave::alternate(
        rounds,
        || {
            for _ in 0..block {
                black_box(paper.step(&mut run, ks));
                ks += 1;
            }
        },
        || {
            for _ in 0..block {
                black_box(paper.yardstick(&mut buffers, ky));
                ky += 1;
            }
        },
    );
    let per = 1e6 / block as f64;
    println!(
        "{rounds} pairs of {block} samples: one sample {:.3} µs, 3 × (RNEA + Jacobian) {:.3} µs \
         (medians); sample / yardstick per pair: median {:.3}, quartiles {:.3}–{:.3}",
        times.a * per,
        times.b * per,
        times.ratio,
        times.quartiles.0,
        times.quartiles.1
    );
}
