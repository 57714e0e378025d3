//! `--watch`: `check`, `validate` and `log` run again on every save of the scene or of
//! its URDFs, print bad input and go on watching.

mod common;

use common::{ROOT, variant, with_puma560};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// How long one run may take in a debug build on a loaded machine.
const RUN: Duration = Duration::from_secs(180);

/// A `coarm … --watch` process, its stdout and stderr lines as they come; killed on drop.
struct Watching {
    child: Child,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl Watching {
    fn start(args: &[&str]) -> Watching {
        let mut child = Command::new(env!("CARGO_BIN_EXE_coarm"))
            .args(args)
            .arg("--watch")
            .env_remove("NO_COLOR")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("coarm starts");
        let (tx, lines) = channel();
        let out = child.stdout.take().unwrap();
        let err = child.stderr.take().unwrap();
        let tx2 = tx.clone();
        std::thread::spawn(move || {
            for l in BufReader::new(out).lines().map_while(Result::ok) {
                let _ = tx.send(l);
            }
        });
        std::thread::spawn(move || {
            for l in BufReader::new(err).lines().map_while(Result::ok) {
                let _ = tx2.send(l);
            }
        });
        Watching {
            child,
            lines,
            seen: Vec::new(),
        }
    }

    /// Reads lines until one contains `text` and returns it; panics with all lines seen
    /// after `RUN`.
    fn until(&mut self, text: &str) -> String {
        let end = Instant::now() + RUN;
        loop {
            match self
                .lines
                .recv_timeout(end.saturating_duration_since(Instant::now()))
            {
                Ok(l) => {
                    self.seen.push(l.clone());
                    if l.contains(text) {
                        return l;
                    }
                }
                Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => {
                    panic!("no line with {text:?}; seen:\n{}", self.seen.join("\n"))
                }
            }
        }
    }

    /// Reads lines until each of `texts` has been in one, in any order (stdout and
    /// stderr come through separate pipes); returns those lines, in the order of `texts`.
    fn until_all(&mut self, texts: &[&str]) -> Vec<String> {
        let mut found: Vec<Option<String>> = vec![None; texts.len()];
        let end = Instant::now() + RUN;
        while found.iter().any(Option::is_none) {
            let Ok(l) = self
                .lines
                .recv_timeout(end.saturating_duration_since(Instant::now()))
            else {
                panic!("not all of {texts:?}; seen:\n{}", self.seen.join("\n"))
            };
            self.seen.push(l.clone());
            for (t, f) in texts.iter().zip(&mut found) {
                if f.is_none() && l.contains(t) {
                    *f = Some(l.clone());
                }
            }
        }
        found.into_iter().flatten().collect()
    }

    /// The lines that come within `quiet` (none expected).
    fn drain_for(&mut self, quiet: Duration) -> Vec<String> {
        let end = Instant::now() + quiet;
        let mut more = Vec::new();
        while let Ok(l) = self
            .lines
            .recv_timeout(end.saturating_duration_since(Instant::now()))
        {
            more.push(l);
        }
        more
    }

    fn still_running(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }
}

impl Drop for Watching {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Saves `text` to `path` as editors do: a temporary file beside it, renamed over it,
/// then its mode set: one save, several file events.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
    let mode = std::fs::metadata(path).unwrap().permissions();
    std::fs::set_permissions(path, mode).unwrap();
}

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
