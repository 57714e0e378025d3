//! Helpers shared by the end-to-end tests of the `coarm` binary.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
