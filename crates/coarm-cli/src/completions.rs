//! `coarm completions SHELL`: the shell's completion script for coarm, on stdout.

use crate::InputError;
use clap_complete::Shell;

/// Arguments of `coarm completions`.
#[derive(clap::Args)]
pub struct Args {
    /// The shell: bash, zsh, fish, powershell or elvish.
    shell: Shell,
}

/// Prints the completion script of `cli` for the shell.
pub fn run(args: &Args, mut cli: clap::Command) -> Result<(), InputError> {
    let name = cli.get_name().to_string();
    clap_complete::generate(args.shell, &mut cli, name, &mut std::io::stdout());
    Ok(())
}
