//! How every command talks to a person: `--quiet`, `--color` and `NO_COLOR`.
//!
//! Styled text carries ANSI escapes; it is printed through `anstream`, which drops them
//! unless colour is on: `--color always`, or `auto` (the default) on a terminal without
//! `NO_COLOR` set.

use anstyle::{AnsiColor, Style};
use std::ffi::OsString;
use std::fmt::Display;
use std::sync::atomic::{AtomicBool, Ordering};

/// The options every command takes.
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct Global {
    /// Print only errors, warnings and the output asked for (tables, JSON, CSV): no
    /// progress, notes or summaries; `check` and `validate` then answer by exit code.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Colour the output: auto (on a terminal, unless NO_COLOR is set), always, never.
    #[arg(long, value_enum, value_name = "WHEN", global = true, default_value_t = ColorWhen::Auto)]
    pub color: ColorWhen,
}

/// When to colour the output.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColorWhen {
    /// On a terminal, unless `NO_COLOR` is set.
    Auto,
    /// Always, also into a pipe or file.
    Always,
    /// Never.
    Never,
}

impl ColorWhen {
    fn choice(self) -> anstream::ColorChoice {
        match self {
            ColorWhen::Auto => anstream::ColorChoice::Auto,
            ColorWhen::Always => anstream::ColorChoice::Always,
            ColorWhen::Never => anstream::ColorChoice::Never,
        }
    }
}

static QUIET: AtomicBool = AtomicBool::new(false);

/// Applies the global options for the rest of the run.
pub fn apply(global: &Global) {
    QUIET.store(global.quiet, Ordering::Relaxed);
    global.color.choice().write_global();
}

/// Applies a `--color` given on the command line before it is parsed, so that clap's
/// own help and errors follow it too. The last one counts, as clap takes it.
pub fn apply_color_before_parsing(args: impl IntoIterator<Item = OsString>) {
    let args: Vec<OsString> = args.into_iter().collect();
    let mut when = None;
    for (i, a) in args.iter().enumerate() {
        let value = match a.to_str() {
            Some("--color") => args.get(i + 1).and_then(|v| v.to_str()),
            Some(a) => a.strip_prefix("--color="),
            None => None,
        };
        if let Some(v) = value.and_then(|v| clap::ValueEnum::from_str(v, true).ok()) {
            when = Some(v);
        }
    }
    if let Some(w) = when {
        ColorWhen::choice(w).write_global();
    }
}

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// A good outcome.
pub const GOOD: Style = AnsiColor::Green.on_default().bold();
/// A violated limit or a failed check.
pub const BAD: Style = AnsiColor::Red.on_default().bold();
/// Something not checked, or a warning.
pub const WARN: Style = AnsiColor::Yellow.on_default();

/// Separators and other scaffolding.
pub const DIM: Style = Style::new().dimmed();

/// `text` in `style` (escapes that `print`/`eprint` drop when colour is off).
pub fn paint(style: Style, text: impl Display) -> String {
    format!("{style}{text}{style:#}")
}

/// Prints a result on stdout (always; it may carry styles).
pub fn print(text: impl Display) {
    anstream::print!("{text}");
}

/// Prints a summary or note on stdout, unless `--quiet`.
pub fn say(text: impl Display) {
    if !quiet() {
        anstream::println!("{text}");
    }
}

/// Prints a note on stderr, unless `--quiet`.
pub fn note(text: impl Display) {
    if !quiet() {
        anstream::eprintln!("{text}");
    }
}

/// Prints a warning on stderr (also with `--quiet`).
pub fn warn(text: impl Display) {
    anstream::eprintln!("{}", paint(WARN, format_args!("warning: {text}")));
}

/// Prints an error on stderr.
pub fn error(text: impl Display) {
    anstream::eprintln!("{text}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paint_wraps_the_text_in_a_style_and_its_reset() {
        let s = paint(BAD, "INFEASIBLE");
        assert!(s.starts_with("\x1b["), "{s:?}");
        assert!(s.ends_with("\x1b[0m"), "{s:?}");
        assert!(s.contains("INFEASIBLE"));
    }
}
