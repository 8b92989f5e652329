//! The `grade` command. Only this binary prints; the library returns values and typed errors.
//!
//! Exit codes: 0 passed (or valid), 1 failed (or invalid), 2 could not grade.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use shadergrade::frontend::{self, FrontendError, InputLimits};

#[derive(Parser)]
#[command(
    name = "grade",
    version,
    about = "Grade the lab's shaders: validate, render, compare."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate shader files: the lab's OpenGL GLSL, checked by naga, errors on your own lines.
    Validate {
        /// Shader files; the stage comes from the name (`*_vertex.glsl`, `*.frag`, ...).
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print the GLSL handed to naga after the rewrite (for debugging the grader).
        #[arg(long)]
        show_generated: bool,
    },
}

/// What a run ended with, mapped to the exit code.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Passed = 0,
    Failed = 1,
    CouldNotGrade = 2,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(outcome) => ExitCode::from(outcome as u8),
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(Outcome::CouldNotGrade as u8)
        }
    }
}

fn run(cli: Cli) -> Result<Outcome> {
    match cli.command {
        Command::Validate {
            files,
            show_generated,
        } => Ok(validate(&files, show_generated)),
    }
}

fn validate(files: &[PathBuf], show_generated: bool) -> Outcome {
    let color = std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let limits = InputLimits::default();
    let mut outcome = Outcome::Passed;
    for path in files {
        match frontend::validate_file(path, &limits) {
            Ok(compiled) => {
                println!("{}: valid {} shader", path.display(), compiled.stage);
                if show_generated {
                    println!("{}", compiled.generated.text);
                }
            }
            Err(FrontendError::Invalid(diagnostics)) => {
                println!("{}: invalid", path.display());
                print!("{}", diagnostics.render(color));
                outcome = outcome.max(Outcome::Failed);
            }
            Err(error @ (FrontendError::UnknownStage { .. } | FrontendError::TimedOut { .. })) => {
                println!("{}: invalid", path.display());
                println!("error: {error}");
                outcome = outcome.max(Outcome::Failed);
            }
            Err(error) => {
                println!("{}: could not be validated", path.display());
                println!("error: {error}");
                outcome = outcome.max(Outcome::CouldNotGrade);
            }
        }
    }
    outcome
}
