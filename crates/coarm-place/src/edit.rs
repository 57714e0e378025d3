//! The placed bases written into the scene's text with toml_edit: each arm's `base`
//! gets the new `xyz` and `rpy_deg` and a trailing comment; every other line, comment
//! and spacing stays as it was.

use crate::PlaceError;
use crate::pose::BasePose;
use std::path::{Component, Path, PathBuf};
use toml_edit::{DocumentMut, InlineTable, Item, Value};

/// The scene text with arm `name`'s base at `pose` (for each pair), `note` as the base
/// line's trailing comment; `file` names the scene in messages.
pub fn write_bases(
    text: &str,
    file: &str,
    bases: &[(String, BasePose, String)],
) -> Result<String, PlaceError> {
    let edit = |message: String| edit_error(file, message);
    let mut doc = document(text, file)?;
    let arms = doc
        .get_mut("arm")
        .and_then(Item::as_array_of_tables_mut)
        .ok_or_else(|| edit("expected [[arm]] tables, found none".into()))?;
    for (name, pose, note) in bases {
        let table = arms
            .iter_mut()
            .find(|t| t.get("name").and_then(Item::as_str) == Some(name))
            .ok_or_else(|| edit(format!("expected an [[arm]] named \"{name}\", found none")))?;
        let mut base = match table.get("base").and_then(Item::as_inline_table) {
            Some(inline) => inline.clone(),
            None => InlineTable::new(),
        };
        for key in ["rpy", "quat"] {
            base.remove(key);
        }
        set(&mut base, "xyz", [pose.x, pose.y, pose.z]);
        set(
            &mut base,
            "rpy_deg",
            [pose.roll, pose.pitch, pose.yaw].map(|a| (a.to_degrees() * 100.0).round() / 100.0),
        );
        base.fmt();
        let mut value = Value::InlineTable(base);
        let prefix = table
            .get("base")
            .and_then(Item::as_value)
            .and_then(|v| {
                v.decor()
                    .prefix()
                    .and_then(|p| p.as_str())
                    .map(str::to_string)
            })
            .unwrap_or_else(|| " ".into());
        value.decor_mut().set_prefix(prefix);
        value.decor_mut().set_suffix(format!("  # {note}"));
        // Replacing the item, not the entry, keeps the key's own decor (comments above it).
        match table.get_mut("base") {
            Some(item) => *item = Item::Value(value),
            None => {
                table.insert("base", Item::Value(value));
            }
        }
    }
    Ok(doc.to_string())
}

/// A problem editing scene `file`.
fn edit_error(file: &str, message: String) -> PlaceError {
    PlaceError::Edit {
        file: file.to_string(),
        message,
    }
}

/// The scene text as an editable TOML document.
fn document(text: &str, file: &str) -> Result<DocumentMut, PlaceError> {
    text.parse()
        .map_err(|e: toml_edit::TomlError| edit_error(file, e.to_string()))
}

/// Sets `key` of an inline table to three numbers, keeping the old value's spacing.
fn set(table: &mut InlineTable, key: &str, xs: [f64; 3]) {
    // −0.0 reads as 0.0 (adding 0.0 drops the sign of a zero).
    let mut value = Value::Array(xs.iter().map(|x| x + 0.0).collect());
    if let Some(old) = table.get(key) {
        *value.decor_mut() = old.decor().clone();
    } else {
        value.decor_mut().set_prefix(" ");
    }
    table.insert(key, value);
}

/// The scene text with every arm's `urdf` written relative to `folder` (where the text
/// will be saved); `urdfs` are the arms' URDF paths, by name, as the scene resolved them.
pub fn move_urdfs(
    text: &str,
    file: &str,
    urdfs: &[(String, PathBuf)],
    folder: &Path,
) -> Result<String, PlaceError> {
    let mut doc = document(text, file)?;
    let Some(arms) = doc.get_mut("arm").and_then(Item::as_array_of_tables_mut) else {
        return Ok(text.to_string());
    };
    for table in arms.iter_mut() {
        let name = table.get("name").and_then(Item::as_str).map(str::to_string);
        let Some((_, urdf)) = urdfs.iter().find(|(n, _)| Some(n) == name.as_ref()) else {
            continue;
        };
        if let Some(Item::Value(old)) = table.get_mut("urdf") {
            let mut value = Value::from(relative(urdf, folder).display().to_string());
            *value.decor_mut() = old.decor().clone();
            *old = value;
        }
    }
    Ok(doc.to_string())
}

/// `path` as seen from `folder` (both made absolute against the working directory);
/// absolute when they share no folder but the root.
pub(crate) fn relative(path: &Path, folder: &Path) -> PathBuf {
    let absolute = |p: &Path| {
        let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        p.components().fold(PathBuf::new(), |mut acc, c| {
            match c {
                Component::ParentDir => {
                    acc.pop();
                }
                Component::CurDir => {}
                c => acc.push(c),
            }
            acc
        })
    };
    let (p, f) = (absolute(path), absolute(folder));
    let common = p
        .components()
        .zip(f.components())
        .take_while(|(a, b)| a == b)
        .count();
    // Sharing only the root, a relative path would climb all the way up: absolute reads better.
    if common <= 1 {
        return p;
    }
    let mut rel = PathBuf::new();
    for _ in f.components().skip(common) {
        rel.push("..");
    }
    for c in p.components().skip(common) {
        rel.push(c);
    }
    rel
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &str = "# a pair\n[[arm]]\nname = \"a\"\n# by hand\nbase = { xyz = [1.0, 2.0, 3.0], quat = [0.0, 0.0, 0.0, 1.0] }   # old\ntool = { link = \"tool\" }\n\n[[arm]]\nname = \"b\"\n";

    #[test]
    fn a_base_is_replaced_and_every_comment_stays() {
        let pose = BasePose {
            x: 0.5,
            y: -0.25,
            z: 3.0,
            yaw: std::f64::consts::FRAC_PI_2,
            roll: 0.0,
            pitch: 0.0,
        };
        let out = write_bases(SCENE, "s.toml", &[("a".into(), pose, "placed".into())]).unwrap();
        assert_eq!(
            out,
            "# a pair\n[[arm]]\nname = \"a\"\n# by hand\nbase = { xyz = [0.5, -0.25, 3.0], rpy_deg = [0.0, 0.0, 90.0] }  # placed\ntool = { link = \"tool\" }\n\n[[arm]]\nname = \"b\"\n"
        );
        let added = write_bases(SCENE, "s.toml", &[("b".into(), pose, "placed".into())]).unwrap();
        assert!(added.ends_with("name = \"b\"\nbase = { xyz = [0.5, -0.25, 3.0], rpy_deg = [0.0, 0.0, 90.0] }  # placed\n"), "{added}");
    }

    #[test]
    fn an_arm_that_is_not_there_is_named() {
        let pose = BasePose::of(&nalgebra::Isometry3::identity());
        let e = write_bases(SCENE, "s.toml", &[("c".into(), pose, String::new())]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.toml: expected an [[arm]] named \"c\", found none"
        );
    }

    #[test]
    fn relative_paths_climb_out_of_the_scene_s_folder() {
        assert_eq!(
            relative(Path::new("/a/robots/x.urdf"), Path::new("/a/scenes")),
            Path::new("../robots/x.urdf")
        );
        assert_eq!(
            relative(Path::new("/a/x.urdf"), Path::new("/a")),
            Path::new("x.urdf")
        );
        assert_eq!(
            relative(Path::new("/a/x.urdf"), Path::new("/b/c")),
            Path::new("/a/x.urdf")
        );
    }
}
