//! Helpers for the tests that run `render --listen` and `render worker`
//! processes on loopback: start them, read their standard error line by
//! line, and wait for a line (never a sleep).
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// The `render` binary under test.
pub const RENDER: &str = env!("CARGO_BIN_EXE_render");

/// Generous: the machine is shared.
pub const PATIENCE: Duration = Duration::from_secs(60);

/// The small shipped scene and its view, and the options of every render.
pub fn scene_args() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let s = |p: &str| root.join(p).display().to_string();
    [
        s("scenes/cornell/cornell.rad"),
        "-vf".into(),
        s("scenes/cornell/front.vf"),
    ]
    .into_iter()
    .chain(
        "-x 64 -y 64 -ab 0 --strategy window --windows 16 --no-progress"
            .split(' ')
            .map(String::from),
    )
    .collect()
}

/// A process whose standard error is read line by line.
pub struct Proc {
    pub child: Child,
    lines: Receiver<String>,
    /// Every line read so far.
    pub seen: Vec<String>,
}

impl Proc {
    /// Starts `render` with `args` and `env`.
    pub fn start(args: &[String], env: &[(&str, &str)]) -> Proc {
        let mut cmd = Command::new(RENDER);
        cmd.args(args)
            .env_remove("RADFARM_TOKEN")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        for (k, v) in env {
            cmd.env(k, v);
        }
        let mut child = cmd.spawn().expect("start render");
        let err = child.stderr.take().unwrap();
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Proc {
            child,
            lines,
            seen: Vec::new(),
        }
    }

    /// Waits for a line containing `what`; returns it. Panics with every
    /// line seen if none comes before `PATIENCE` or the stream ends.
    pub fn wait_for(&mut self, what: &str) -> String {
        if let Some(l) = self.seen.iter().find(|l| l.contains(what)) {
            return l.clone();
        }
        let end = Instant::now() + PATIENCE;
        loop {
            let left = end.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(line) => {
                    self.seen.push(line.clone());
                    if line.contains(what) {
                        return line;
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    panic!("no line with {what:?}; seen: {:#?}", self.seen)
                }
                Err(RecvTimeoutError::Disconnected) => {
                    panic!("stream ended without {what:?}; seen: {:#?}", self.seen)
                }
            }
        }
    }

    /// Waits for the process to exit; its status code and every line.
    pub fn finish(mut self) -> (Option<i32>, Vec<String>) {
        let end = Instant::now() + PATIENCE;
        let status = loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                break s;
            }
            if Instant::now() > end {
                let _ = self.child.kill();
                panic!("process did not end; seen: {:#?}", self.seen);
            }
            match self.lines.recv_timeout(Duration::from_millis(200)) {
                Ok(line) => self.seen.push(line),
                Err(_) => continue,
            }
        };
        self.seen.extend(self.lines.try_iter());
        // The reader thread may still hold the last lines.
        while let Ok(line) = self.lines.recv_timeout(Duration::from_secs(5)) {
            self.seen.push(line);
        }
        (status.code(), std::mem::take(&mut self.seen))
    }

    /// Sends `signal` to the process.
    pub fn signal(&self, signal: i32) {
        unsafe { libc::kill(self.child.id() as i32, signal) };
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A listening server writing `out`, with `extra` options; returns it and
/// the address it printed.
pub fn server(out: &Path, extra: &[&str], env: &[(&str, &str)]) -> (Proc, String) {
    let mut args = scene_args();
    args.extend(["--listen", "127.0.0.1:0", "--clients", "0", "-o"].map(String::from));
    args.push(out.display().to_string());
    args.extend(extra.iter().map(|s| s.to_string()));
    let mut p = Proc::start(&args, env);
    let line = p.wait_for("listening on ");
    let addr = line.rsplit(' ').next().unwrap().to_string();
    (p, addr)
}

/// A worker named `name` for `addr`, caching in `dir`, with `extra` options.
pub fn worker(addr: &str, name: &str, dir: &Path, extra: &[&str], env: &[(&str, &str)]) -> Proc {
    let mut args: Vec<String> = [
        "worker",
        "--connect",
        addr,
        "--name",
        name,
        "--threads",
        "1",
    ]
    .map(String::from)
    .to_vec();
    args.push("--cache".into());
    args.push(dir.join(name).display().to_string());
    args.extend(extra.iter().map(|s| s.to_string()));
    Proc::start(&args, env)
}

/// The image of one local, single-process render with the same options.
pub fn reference(dir: &Path) -> Vec<u8> {
    let out: PathBuf = dir.join("single.hdr");
    let mut args = scene_args();
    args.extend(["--clients", "1", "-o"].map(String::from));
    args.push(out.display().to_string());
    let (code, lines) = Proc::start(&args, &[]).finish();
    assert_eq!(code, Some(0), "single-process render failed: {lines:#?}");
    std::fs::read(out).unwrap()
}

/// Lines of `lines` containing `what`.
pub fn count(lines: &[String], what: &str) -> usize {
    lines.iter().filter(|l| l.contains(what)).count()
}
