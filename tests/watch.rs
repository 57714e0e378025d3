//! `--watch`: `check`, `validate` and `log` run again on every save of the scene or of
//! its URDFs, print bad input and go on watching.

mod common;

use common::{ROOT, Watching, save, variant, with_puma560};
use std::time::Duration;

#[test]
fn check_runs_again_on_each_save_and_goes_on_after_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "puma_pair_heavy_box", &[]);
    let good = std::fs::read_to_string(&path).unwrap();
    let p = path.to_str().unwrap();
    let mut w = Watching::start(&["check", p, "--dt", "0.05"]);
    w.until("feasible: every joint stays within its limits");

    // Equal shares overload the PUMA 560's wrist (tests/check.rs): infeasible.
    save(
        &path,
        &good.replacen("\nxi = \"max-margin\"", "\nxi = \"equal\"", 1),
    );
    w.until("── run 2: ");
    w.until("INFEASIBLE");
    // The save's three file events made one run.
    let more = w.drain_for(Duration::from_secs(2));
    assert!(!more.iter().any(|l| l.contains("── run")), "{more:?}");

    // A syntax error is printed, located, and the watch goes on.
    save(&path, &good.replacen("[object]", "[object", 1));
    w.until_all(&["── run 3: ", "puma_pair_heavy_box.toml:"]);
    assert!(w.still_running());

    save(&path, &good);
    w.until("── run 4: ");
    w.until("feasible: every joint stays within its limits");
    assert!(w.still_running());
}

#[test]
fn validate_runs_again_when_a_urdf_of_the_scene_changes() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("puma560.urdf");
    let shipped = std::fs::read_to_string(format!("{ROOT}/robots/puma560.urdf")).unwrap();
    std::fs::write(&urdf, &shipped).unwrap();
    let base = variant(dir.path(), "puma_pair_heavy_box", &[]);
    let path = with_puma560(&base, &urdf, dir.path(), "watched.toml");
    let mut w = Watching::start(&["validate", path.to_str().unwrap()]);
    w.until("ok: ");

    // A tool link the URDF no longer has: bad input naming it.
    std::fs::write(&urdf, shipped.replace("\"tool\"", "\"flange\"")).unwrap();
    let lines = w.until_all(&["── run 2: ", "expected a link of"]);
    assert!(lines[0].ends_with("puma560.urdf changed ──"), "{lines:?}");
    assert!(w.still_running());

    std::fs::write(&urdf, &shipped).unwrap();
    w.until("── run 3: ");
    w.until("ok: ");
}

#[test]
fn log_writes_the_carry_again_on_each_save() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "wang1997_board", &[]);
    let good = std::fs::read_to_string(&path).unwrap();
    let mcap = dir.path().join("run.mcap");
    let mut w = Watching::start(&[
        "log",
        path.to_str().unwrap(),
        "-o",
        mcap.to_str().unwrap(),
        "--dt",
        "0.1",
    ]);
    w.until("samples");
    let first = std::fs::read(&mcap).unwrap();
    // A heavier board: other grasp wrenches and torques, so other bytes.
    save(&path, &good.replacen("mass = 4.6 ", "mass = 9.2 ", 1));
    w.until("── run 2: ");
    w.until("samples");
    let second = std::fs::read(&mcap).unwrap();
    assert_ne!(first, second);
    assert!(w.still_running());
}
