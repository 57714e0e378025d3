//! What every command prints for a person: `--quiet`, `--color`, `NO_COLOR`; and the
//! shell completions and manual pages.

mod common;

use common::{coarm, scene, variant};
use std::path::Path;
use std::process::{Command, Output};

/// Runs `coarm` with `args` and the environment variables `env` set (`NO_COLOR` and
/// `CLICOLOR_FORCE` cleared first, so that the caller's terminal settings do not count).
fn coarm_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_coarm"));
    c.args(args)
        .env_remove("NO_COLOR")
        .env_remove("CLICOLOR_FORCE");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("coarm runs")
}

fn text(out: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

const ESC: u8 = 0x1b;

/// A coarse sample step, for speed: the verdicts do not depend on it.
const DT: &str = "0.05";

fn has_escapes(out: &Output) -> bool {
    out.stdout.contains(&ESC) || out.stderr.contains(&ESC)
}

/// The PUMA pair with equal shares: infeasible (exit 1), its table with red cells.
fn infeasible_scene(dir: &Path) -> String {
    variant(
        dir,
        "puma_pair_heavy_box",
        &[("\nxi = \"max-margin\"", "\nxi = \"equal\"")],
    )
    .display()
    .to_string()
}

#[test]
fn quiet_check_answers_by_exit_code_alone() {
    let dir = tempfile::tempdir().unwrap();
    let bad = infeasible_scene(dir.path());
    let good = scene("puma_pair_heavy_box");
    for (path, code) in [(good.as_str(), 0), (bad.as_str(), 1)] {
        let loud = coarm(&["check", path, "--dt", DT]);
        assert_eq!(loud.status.code(), Some(code), "{}", text(&loud));
        assert!(!loud.stdout.is_empty());
        for flag in ["--quiet", "-q"] {
            let quiet = coarm(&["check", flag, path, "--dt", DT]);
            assert_eq!(quiet.status.code(), Some(code), "{}", text(&quiet));
            assert_eq!(text(&quiet), "", "{flag} {path}");
        }
        // The global flag also goes before the command, and --json is still printed.
        let json = coarm(&["--quiet", "check", path, "--json", "--dt", DT]);
        assert_eq!(json.status.code(), Some(code));
        let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
        assert_eq!(v["feasible"], code == 0);
    }
}

#[test]
fn quiet_keeps_errors_and_their_exit_code() {
    let out = coarm(&["check", "--quiet", "no/such/scene.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no/such/scene.toml"),
        "{}",
        text(&out)
    );
    let out = coarm(&["validate", "-q", &scene("wang1997_board")]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(text(&out), "");
}

#[test]
fn quiet_log_writes_its_files_and_says_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("run.mcap");
    let layout = dir.path().join("layout.json");
    let args = |quiet: bool| {
        let mut a = vec![
            "log".to_string(),
            scene("wang1997_board"),
            "-o".into(),
            mcap.display().to_string(),
            "--layout".into(),
            layout.display().to_string(),
        ];
        if quiet {
            a.push("--quiet".into());
        }
        a
    };
    let run = |quiet| {
        let a = args(quiet);
        coarm(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let loud = run(false);
    assert_eq!(loud.status.code(), Some(0), "{}", text(&loud));
    assert!(String::from_utf8_lossy(&loud.stdout).contains("samples"));
    let loud_bytes = std::fs::read(&mcap).unwrap();
    std::fs::remove_file(&mcap).unwrap();
    std::fs::remove_file(&layout).unwrap();

    let quiet = run(true);
    assert_eq!(quiet.status.code(), Some(0), "{}", text(&quiet));
    assert_eq!(text(&quiet), "");
    // The same carry, written in full: the same bytes (the log is deterministic).
    assert_eq!(std::fs::read(&mcap).unwrap(), loud_bytes);
    assert!(std::fs::metadata(&layout).unwrap().len() > 100);
}

#[test]
fn quiet_sweep_writes_every_row_without_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("rows.csv");
    let out = coarm(&[
        "sweep",
        "--quiet",
        &scene("puma_pair_heavy_box"),
        "--vary",
        "object.mass=10..30:3",
        "-o",
        out_path.to_str().unwrap(),
        "--jobs",
        "1",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(text(&out), "");
    let rows = std::fs::read_to_string(&out_path).unwrap();
    assert_eq!(rows.lines().count(), 1 + 3, "{rows}");
}

#[test]
fn colour_only_when_asked_or_on_a_terminal_without_no_color() {
    let dir = tempfile::tempdir().unwrap();
    let bad = infeasible_scene(dir.path());
    // Into a pipe, auto means no colour.
    let auto = coarm_env(&["check", &bad, "--dt", DT], &[]);
    assert_eq!(auto.status.code(), Some(1));
    assert!(!has_escapes(&auto), "{}", text(&auto));
    // --color always colours the pipe too: the verdict in bold red (ESC[1m ESC[31m).
    let always = coarm_env(&["check", "--color", "always", &bad, "--dt", DT], &[]);
    assert_eq!(always.status.code(), Some(1));
    let out = String::from_utf8_lossy(&always.stdout);
    assert!(out.contains("\x1b[1m\x1b[31mINFEASIBLE\x1b[0m"), "{out:?}");
    // --color never and NO_COLOR give plain text, the same as auto into a pipe.
    let never = coarm_env(
        &["check", "--color=never", &bad, "--dt", DT],
        &[("CLICOLOR_FORCE", "1")],
    );
    assert!(!has_escapes(&never), "{}", text(&never));
    let no_color = coarm_env(
        &["check", &bad, "--dt", DT],
        &[("NO_COLOR", "1"), ("CLICOLOR_FORCE", "1")],
    );
    assert!(!has_escapes(&no_color), "{}", text(&no_color));
    assert_eq!(never.stdout, auto.stdout);
    assert_eq!(no_color.stdout, auto.stdout);
    // Without the escapes, the coloured run printed the same table.
    let stripped: Vec<u8> = strip(&always.stdout);
    assert_eq!(stripped, auto.stdout);
}

/// `bytes` without the `ESC [ … m` styles.
fn strip(bytes: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == ESC {
            while i < bytes.len() && bytes[i] != b'm' {
                i += 1;
            }
        } else {
            out.push(bytes[i]);
        }
        i += 1;
    }
    out
}

#[test]
fn color_applies_to_every_command_and_to_the_help() {
    let good = scene("wang1997_board");
    let always = coarm_env(&["validate", &good, "--color", "always"], &[]);
    assert!(has_escapes(&always), "{}", text(&always));
    let never = coarm_env(&["validate", &good, "--color", "never"], &[]);
    assert!(!has_escapes(&never));
    assert!(text(&never).starts_with("ok: "), "{}", text(&never));
    // Help text is styled by clap, which follows the same choice.
    let help = coarm_env(&["--color", "always", "check", "--help"], &[]);
    assert!(has_escapes(&help), "{}", text(&help));
    let help = coarm_env(&["check", "--help"], &[("NO_COLOR", "1")]);
    assert!(!has_escapes(&help));
    assert!(text(&help).contains("--watch"), "{}", text(&help));
    // A bad --color value is a usage error naming the choices.
    let bad = coarm_env(&["check", &good, "--color", "sometimes"], &[]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad).contains("always"), "{}", text(&bad));
}

#[test]
fn completions_for_each_shell_name_the_commands_and_their_options() {
    for (shell, marker) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef coarm"),
        ("fish", "complete -c coarm"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let out = coarm(&["completions", shell]);
        assert_eq!(out.status.code(), Some(0), "{shell}");
        let script = String::from_utf8(out.stdout).unwrap();
        assert!(script.contains(marker), "{shell}: {marker}");
        for word in ["check", "validate", "watch", "quiet", "color"] {
            assert!(script.contains(word), "{shell}: {word}");
        }
    }
    let out = coarm(&["completions", "tcsh"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bash_accepts_the_completion_script_and_completes_a_command() {
    let Ok(bash) = which("bash") else {
        return;
    };
    let out = coarm(&["completions", "bash"]);
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("coarm.bash");
    std::fs::write(&script, &out.stdout).unwrap();
    // Complete `coarm che` as bash would after a TAB.
    let probe = format!(
        "source {}; COMP_WORDS=(coarm che); COMP_CWORD=1; COMP_LINE='coarm che'; COMP_POINT=9; \
         _coarm coarm che coarm; printf '%s\\n' \"${{COMPREPLY[@]}}\"",
        script.display()
    );
    let out = Command::new(bash).args(["-c", &probe]).output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    let words = String::from_utf8_lossy(&out.stdout);
    assert!(words.lines().any(|w| w == "check"), "{words}");
}

fn which(program: &str) -> Result<std::path::PathBuf, ()> {
    let path = std::env::var_os("PATH").ok_or(())?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
        .ok_or(())
}

#[test]
fn man_prints_roff_and_writes_a_page_per_command() {
    let out = coarm(&["man"]);
    assert_eq!(out.status.code(), Some(0));
    let page = String::from_utf8(out.stdout).unwrap();
    assert!(page.starts_with(".ie \\n(.g .ds Aq"), "{}", &page[..80]);
    assert!(page.contains(".TH coarm 1"), "{page}");
    assert!(page.contains("coarm\\-check(1)"), "{page}");

    let dir = tempfile::tempdir().unwrap();
    let out = coarm(&["man", "--dir", dir.path().to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert_eq!(text(&out), "");
    let mut pages: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    pages.sort();
    for p in ["coarm.1", "coarm-check.1", "coarm-log.1", "coarm-man.1"] {
        assert!(pages.iter().any(|x| x == p), "{p} in {pages:?}");
    }
    let check = std::fs::read_to_string(dir.path().join("coarm-check.1")).unwrap();
    assert!(check.contains("\\-\\-watch"), "{check}");
}

/// A reader that stops early (`coarm trace … | head -1`) ends coarm quietly: no panic
/// message, killed by SIGPIPE as Unix tools are, not a crash.
#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_coarm"))
        .args(["trace", &scene("wang1997_board")])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("coarm runs");
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with('{'), "{first}");
    // The reader is dropped: the rest of the megabyte of records meets a closed pipe.
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    // SIGPIPE is signal 13 on Linux and the BSDs.
    assert_eq!(out.status.signal(), Some(13), "{:?}", out.status);
}
