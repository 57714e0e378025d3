//! `--watch`: a command run again on every save of its scene or of the URDFs it names.
//!
//! The files are polled (size and modification time, every [`POLL`]); a change counts
//! once they have stayed the same for [`SETTLE`], so that an editor's save (write a
//! temporary file, rename it over the scene, set its mode) makes one run, not several.

use crate::{InputError, interrupt, ui};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::thread::sleep;
use std::time::{Duration, SystemTime};

/// How often the watched files are looked at.
const POLL: Duration = Duration::from_millis(100);
/// How long the files must stay unchanged before the command runs again.
const SETTLE: Duration = Duration::from_millis(250);

/// The `--watch` option.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Watch {
    /// Run again on every save of the scene or of its URDFs, until Ctrl-C; bad input is
    /// printed and the watch goes on.
    #[arg(long)]
    pub watch: bool,
}

/// Runs `once`; with `--watch`, again after every change of `scene` or its URDFs,
/// each run after a separator line. A watch ends only by Ctrl-C.
pub fn run(
    watch: Watch,
    scene: &Path,
    mut once: impl FnMut() -> Result<ExitCode, InputError>,
) -> ExitCode {
    if !watch.watch {
        return crate::exit(once());
    }
    let mut run = 1;
    loop {
        let files = inputs(scene);
        let before = stamps(&files);
        crate::exit(once());
        if run == 1 {
            ui::note(ui::paint(
                ui::DIM,
                format_args!("watching {} files; Ctrl-C stops", files.len()),
            ));
        }
        let Some(changed) = wait_for_change(&files, before) else {
            return ExitCode::from(interrupt::EXIT_CODE);
        };
        run += 1;
        ui::say(ui::paint(
            ui::DIM,
            format_args!("── run {run}: {} changed ──", changed.display()),
        ));
    }
}

/// The files a run of `scene` reads: the scene and, when it loads, its arms' URDFs.
fn inputs(scene: &Path) -> Vec<PathBuf> {
    let mut files = vec![scene.to_path_buf()];
    if let Ok(s) = coarm_scene::Scene::load(scene) {
        for urdf in s
            .arms
            .iter()
            .filter_map(|a| a.robot.as_ref())
            .map(|r| &r.urdf)
        {
            if !files.contains(urdf) {
                files.push(urdf.clone());
            }
        }
    }
    files
}

/// What tells a file's versions apart: its size and modification time (`None`: absent).
type Stamp = Option<(u64, SystemTime)>;

fn stamps(files: &[PathBuf]) -> Vec<Stamp> {
    files
        .iter()
        .map(|f| {
            let m = std::fs::metadata(f).ok()?;
            Some((m.len(), m.modified().ok()?))
        })
        .collect()
}

/// Waits until one of `files` differs from `before` and has settled; returns the first
/// that changed, or `None` on Ctrl-C (when caught, as `log` does).
fn wait_for_change(files: &[PathBuf], before: Vec<Stamp>) -> Option<PathBuf> {
    let mut now = loop {
        if interrupt::requested() {
            return None;
        }
        sleep(POLL);
        let now = stamps(files);
        if now != before {
            break now;
        }
    };
    loop {
        sleep(SETTLE);
        let again = stamps(files);
        if again == now {
            break;
        }
        now = again;
    }
    let changed = before.iter().zip(&now).position(|(b, n)| b != n);
    Some(files[changed.unwrap_or(0)].clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rewritten_file_is_told_apart_from_an_untouched_one() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.toml");
        let b = dir.path().join("b.urdf");
        std::fs::write(&a, "x = 1\n").unwrap();
        std::fs::write(&b, "<robot/>").unwrap();
        let files = vec![a.clone(), b.clone()];
        let before = stamps(&files);
        assert_eq!(stamps(&files), before);
        // A save that keeps the size (a digit changed) still differs, by its time.
        sleep(Duration::from_millis(20));
        std::fs::write(&b, "<robot/>").unwrap();
        assert_eq!(wait_for_change(&files, before), Some(b));
    }

    #[test]
    fn a_deleted_file_is_a_change_and_the_scene_alone_is_watched_while_it_fails() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("scene.toml");
        std::fs::write(&a, "not a scene").unwrap();
        assert_eq!(inputs(&a), vec![a.clone()]);
        let before = stamps(std::slice::from_ref(&a));
        std::fs::remove_file(&a).unwrap();
        assert_eq!(stamps(std::slice::from_ref(&a)), vec![None]);
        assert_ne!(before, vec![None]);
    }
}
