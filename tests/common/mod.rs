//! Helpers shared by the end-to-end tests of the `coarm` binary.
#![allow(dead_code)] // each test binary uses its own subset

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// The repository root.
pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// Runs `coarm` with `args`.
pub fn coarm(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coarm"))
        .args(args)
        .output()
        .expect("coarm runs")
}

/// The path of a shipped scene.
pub fn scene(name: &str) -> String {
    format!("{ROOT}/scenes/{name}.toml")
}

/// A shipped scene changed by `edits` (each replaced once, and required to be there),
/// written to `dir` with absolute URDF paths.
pub fn variant(dir: &Path, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let mut text = std::fs::read_to_string(scene(name)).unwrap();
    text = text.replace("\"../robots/", &format!("\"{ROOT}/robots/"));
    for (from, to) in edits {
        assert!(text.contains(from), "{name} lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

/// The `package://` URL of the forearm box mesh of [`forearm_mesh_package`].
pub const FOREARM_MESH_URL: &str = "package://forearm_meshes/meshes/link_4.stl";

/// A package `forearm_meshes` under `root` whose `meshes/link_4.stl` is
/// tests/data/meshes/forearm_box.stl; returns that file.
pub fn forearm_mesh_package(root: &Path) -> PathBuf {
    let pkg = root.join("forearm_meshes");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::write(pkg.join("package.xml"), "<package/>").unwrap();
    let stl = pkg.join("meshes/link_4.stl");
    std::fs::copy(format!("{ROOT}/tests/data/meshes/forearm_box.stl"), &stl).unwrap();
    stl
}

/// robots/puma560.urdf with the `<geometry>` of link_4's collision replaced by
/// `geometry`, written to `dir/name`.
pub fn puma560_with_forearm(dir: &Path, name: &str, geometry: &str) -> PathBuf {
    let puma = std::fs::read_to_string(format!("{ROOT}/robots/puma560.urdf")).unwrap();
    let link_4 = puma.find(r#"<link name="link_4""#).unwrap();
    let at = link_4 + puma[link_4..].find("<collision>").unwrap();
    let start = at + puma[at..].find("<geometry>").unwrap();
    let end = at + puma[at..].find("</geometry>").unwrap() + "</geometry>".len();
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!("{}{geometry}{}", &puma[..start], &puma[end..]),
    )
    .unwrap();
    path
}

/// The scene file `scene` with its robots/puma560.urdf replaced by `urdf`, written to
/// `dir/name`.
pub fn with_puma560(scene: &Path, urdf: &Path, dir: &Path, name: &str) -> PathBuf {
    let shipped = format!("{ROOT}/robots/puma560.urdf");
    let text = std::fs::read_to_string(scene).unwrap();
    assert!(text.contains(&shipped), "{}", scene.display());
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(&shipped, urdf.to_str().unwrap(), 1)).unwrap();
    path
}

/// The JSON on stdout of a run that must have exited 0 (stderr shown otherwise).
pub fn json_ok(out: &Output) -> serde_json::Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The element of the JSON array `list` whose `name` is `name`.
pub fn named<'a>(list: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    list.as_array()
        .unwrap_or_else(|| panic!("{list} is not an array"))
        .iter()
        .find(|e| e["name"] == name)
        .unwrap_or_else(|| panic!("no {name} in {list}"))
}

/// How long one run may take in a debug build on a loaded machine.
pub const RUN: Duration = Duration::from_secs(180);

/// A `coarm … --watch` process, its stdout and stderr lines as they come; killed on drop.
pub struct Watching {
    child: Child,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl Watching {
    pub fn start(args: &[&str]) -> Watching {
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
    pub fn until(&mut self, text: &str) -> String {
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
    pub fn until_all(&mut self, texts: &[&str]) -> Vec<String> {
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
    pub fn drain_for(&mut self, quiet: Duration) -> Vec<String> {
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

    pub fn still_running(&mut self) -> bool {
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
pub fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("toml.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
    let mode = std::fs::metadata(path).unwrap().permissions();
    std::fs::set_permissions(path, mode).unwrap();
}
