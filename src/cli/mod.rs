//! The `render` command line (Radiance's rpict, with rad's habit of taking
//! scene files directly): options in rpict's spelling, output by extension.

mod ambient;
pub mod args;
pub mod compare;
pub mod distributed;
mod listen;
mod output;
mod run;
mod setup;
pub mod simulate;
mod stats;
mod worker;

pub use args::{split_args, RenderArgs};
pub use stats::{process_cpu_seconds, RenderStats};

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
    clap_argv.extend(split.rest);
    let args = match RenderArgs::try_parse_from(&clap_argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match run::render(&args, &split.view, &split.ambient_list) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("render: {e}");
            1
        }
    }
}
