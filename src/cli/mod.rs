//! The `render` command line (Radiance's rpict, with rad's habit of taking
//! scene files directly): options in rpict's spelling, output by extension.
//!
//! Files, and the cli files each imports (a tree: no two import each
//! other): `run` (one render: `settings`, `ambient`, `output`, `farm_args`,
//! `args`, `words`, `stats`, `error`); `settings` (the typed settings, made
//! once: `args`, `words`, `error`); `args` (clap: `farm_args`, `words`);
//! `farm_args` (`--strategy` and `--listen`, mapped to the farm's
//! configuration: `words`, `error`); `ambient` (`-af`: `stats`, `error`);
//! `output` and `compare` (`error`); `worker` (`farm_args`, `error`);
//! `simulate` (`farm_args`); `words`, `stats` and `error` import none.

mod ambient;
pub mod args;
pub mod compare;
mod error;
pub mod farm_args;
mod output;
mod run;
mod settings;
pub mod simulate;
mod stats;
pub mod words;
mod worker;

pub use args::RenderArgs;
pub use error::RenderError;
pub use stats::{process_cpu_seconds, RenderStats};
pub use words::{split_args, SplitArgs, Switch};

use clap::Parser;

/// Runs the command with the process's arguments; returns the exit status.
pub fn main() -> i32 {
    let argv: Vec<String> = std::env::args().collect();
    run_with(&argv)
}

/// Runs the command with the given arguments (`argv[0]` is the program).
pub fn run_with(argv: &[String]) -> i32 {
    match argv.get(1).map(String::as_str) {
        Some("compare") => return compare::run(&argv[1..]),
        Some("simulate") => return simulate::run(&argv[1..]),
        Some("worker") => return worker::run(&argv[1..]),
        _ => {}
    }
    let split = split_args(argv.get(1..).unwrap_or(&[]));
    let mut clap_argv = vec![argv.first().cloned().unwrap_or_else(|| "render".into())];
    clap_argv.extend(split.rest.iter().cloned());
    let args = match RenderArgs::try_parse_from(&clap_argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match run::render(&args, &split) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("render: {e}");
            1
        }
    }
}
