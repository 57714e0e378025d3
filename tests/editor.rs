//! Editing scenes in an editor: the shipped scenes name the committed JSON Schema in a
//! taplo `#:schema` directive, that file is what `coarm schema` prints, and the directive
//! line leaves coarm's parsing and its located errors alone.

mod common;

use common::{ROOT, coarm, variant};

/// The directive the TOML language servers (taplo, Even Better TOML) read: a path
/// relative to the scene file.
const DIRECTIVE: &str = "#:schema ./scene.schema.json";

fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let mut paths: Vec<_> = std::fs::read_dir(format!("{ROOT}/scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty());
    paths
}

#[test]
fn the_committed_schema_is_what_coarm_schema_prints() {
    let out = coarm(&["schema"]);
    assert_eq!(out.status.code(), Some(0));
    let committed = std::fs::read(format!("{ROOT}/scenes/scene.schema.json")).unwrap();
    assert!(
        out.stdout == committed,
        "scenes/scene.schema.json is stale: run `coarm schema > scenes/scene.schema.json`"
    );
}

#[test]
fn the_schema_is_draft_7_which_taplo_reads() {
    // taplo validates with draft 4–7 and resolves `definitions`; draft 2020-12's `$defs`
    // and `prefixItems` are not in what it documents.
    let out = coarm(&["schema"]);
    let schema: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        schema["$schema"], "http://json-schema.org/draft-07/schema#",
        "{schema}"
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for newer in [
        "$defs",
        "prefixItems",
        "unevaluatedProperties",
        "$dynamicRef",
    ] {
        assert!(!text.contains(newer), "{newer}");
    }
    assert!(
        text.contains("\"$ref\": \"#/definitions/"),
        "refs into definitions"
    );
}

#[test]
fn every_shipped_scene_opens_with_the_directive_and_its_schema_is_there() {
    for path in shipped_scenes() {
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().next(), Some(DIRECTIVE), "{}", path.display());
        let target = DIRECTIVE.strip_prefix("#:schema ").unwrap();
        let schema = path.parent().unwrap().join(target);
        assert!(
            schema.is_file(),
            "{} → {}",
            path.display(),
            schema.display()
        );
        let out = coarm(&["validate", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}", path.display());
    }
}

/// The 1-based line of the first line of `text` that starts with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    1 + text
        .lines()
        .position(|l| l.starts_with(prefix))
        .unwrap_or_else(|| panic!("no line starts with {prefix:?}"))
}

#[test]
fn errors_are_located_on_the_lines_of_the_file_with_its_directive() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "puma_pair_heavy_box",
        &[("mass = 30.0 ", "mass = \"heavy\" ")],
    );
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with(DIRECTIVE));
    let line = line_of(&text, "mass = \"heavy\"");
    let out = coarm(&["validate", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let at = format!("puma_pair_heavy_box.toml:{line}:");
    assert!(err.contains(&at), "expected {at} in {err}");
    // The same error without the directive line sits one line up.
    let bare = dir.path().join("bare.toml");
    std::fs::write(
        &bare,
        text.strip_prefix(DIRECTIVE)
            .unwrap()
            .trim_start_matches('\n'),
    )
    .unwrap();
    let out = coarm(&["validate", bare.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("bare.toml:{}:", line - 1)), "{err}");
}
