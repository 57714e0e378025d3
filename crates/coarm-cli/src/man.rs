//! `coarm man`: the manual page coarm(1) on stdout, or one page per command in a folder.

use crate::{InputError, ui};
use std::path::PathBuf;

/// Arguments of `coarm man`.
#[derive(clap::Args)]
pub struct Args {
    /// Write coarm.1 and a page per command (coarm-check.1, …) into this folder instead.
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
}

/// Prints or writes the manual pages of `cli`.
pub fn run(args: &Args, cli: clap::Command) -> Result<(), InputError> {
    let Some(dir) = &args.dir else {
        return clap_mangen::Man::new(cli)
            .render(&mut std::io::stdout())
            .map_err(|e| InputError(format!("coarm man: cannot write the page: {e}")));
    };
    std::fs::create_dir_all(dir)
        .and_then(|()| clap_mangen::generate_to(cli, dir))
        .map_err(|e| InputError(format!("{}: cannot write the pages: {e}", dir.display())))?;
    ui::say(format_args!("manual pages written to {}", dir.display()));
    Ok(())
}
