//! The check bench's paper-scene ratio (`whole/mod.rs`: `check` against the run it is
//! built on, dt = 0.1 ms, 32 001 samples), timed in alternation (`interleave/mod.rs`).
//!
//! `cargo bench -p coarm-carry --bench check_interleaved [-- ROUNDS]` (default 15).

mod interleave;
mod whole;

use coarm_scene::Scene;
use std::hint::black_box;
use std::path::Path;

fn main() {
    let rounds = interleave::rounds(15);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/wang1997_board.toml");
    let scene = Scene::load(&path).expect("the paper scene");
    let rigs = coarm_carry::rigs(&scene).expect("its robots");
    let xi = coarm_carry::xi::shares(&scene, &rigs).expect("shares").xi;
    let dt = 1e-4;
    let times = interleave::alternate(
        rounds,
        || {
            black_box(whole::check_all(&scene, &rigs, &xi, dt));
        },
        || {
            black_box(whole::run_all(&scene, &rigs, &xi, dt));
        },
    );
    println!(
        "{rounds} pairs: check {:.1} ms, run {:.1} ms (medians); check / run per pair: \
         median {:.3}, quartiles {:.3}–{:.3}",
        times.a * 1e3,
        times.b * 1e3,
        times.ratio,
        times.quartiles.0,
        times.quartiles.1
    );
}
