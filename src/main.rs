//! The `render` command.

fn main() {
    std::process::exit(radfarm::cli::main());
}
