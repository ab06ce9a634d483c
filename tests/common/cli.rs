//! Running the `prism` binary as a user would.
//!
//! The binary's path is `CARGO_BIN_EXE_prism`, which cargo sets when it
//! builds integration tests and benches with the binary; elsewhere (an
//! example, a build without the binary) these helpers compile but panic
//! when called.

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use assert_cmd::Command;

/// The `prism` binary as an `assert_cmd` command, stdin empty unless
/// given with `write_stdin`.
pub fn prism_cmd() -> Command {
    Command::new(exe())
}

/// The binary's path, looked up when called rather than required at
/// compile time, so that an example or a build without the binary can
/// still use the rest of `common`.
fn exe() -> &'static str {
    match option_env!("CARGO_BIN_EXE_prism") {
        Some(path) => path,
        None => panic!(
            "CARGO_BIN_EXE_prism is unset: only integration tests and benches run the binary"
        ),
    }
}

/// Runs `prism args…` in `dir` (else the current directory) with `stdin`
/// (else empty) and returns (exit code, stdout, stderr); panics if the
/// process was killed or wrote anything but UTF-8.
pub fn run(args: &[&str], dir: Option<&Path>, stdin: Option<&str>) -> (i32, String, String) {
    let mut cmd = prism_cmd();
    cmd.args(args);
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    if let Some(s) = stdin {
        cmd.write_stdin(s);
    }
    let out = cmd.output().expect("prism runs");
    (
        out.status.code().expect("exited, not killed"),
        String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    )
}

/// Runs `prism args…` like [`run`] (stdin empty) and asserts a clean
/// failure: exit `code`, nothing on stdout, exactly one line on stderr,
/// holding every `needle`. Returns stderr.
pub fn fails(args: &[&str], dir: Option<&Path>, code: i32, needles: &[&str]) -> String {
    let (c, out, err) = run(args, dir, None);
    assert_eq!(c, code, "exit code of {args:?}; stderr: {err}");
    assert!(out.is_empty(), "no stdout on failure of {args:?}: {out}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one stderr line: {err}"
    );
    for n in needles {
        assert!(
            err.contains(n),
            "stderr of {args:?} should name {n:?}: {err}"
        );
    }
    err
}

/// Runs `prism args…` in `dir`, stdin empty, killed after `limit` (exit
/// `None`, as also for death by a signal). Stdout and stderr go through
/// files, so a large output cannot fill a pipe and stall the child; they
/// are read back lossily, since a misbehaving run is what this is for.
pub fn run_limited(args: &[String], dir: &Path, limit: Duration) -> (Option<i32>, String, String) {
    let capture = tempfile::tempdir().expect("temp dir");
    let (out, err) = (capture.path().join("out"), capture.path().join("err"));
    let mut child = std::process::Command::new(exe())
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out).expect("stdout file"))
        .stderr(std::fs::File::create(&err).expect("stderr file"))
        .spawn()
        .expect("prism runs");
    let start = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status.code();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let read =
        |p: &Path| String::from_utf8_lossy(&std::fs::read(p).expect("read back")).into_owned();
    (code, read(&out), read(&err))
}
