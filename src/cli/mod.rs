//! The `render` command line (Radiance's rpict and rad).

/// Runs the command; returns the process exit status.
pub fn main() -> i32 {
    0
}
