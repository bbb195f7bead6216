//! `ecoshift ... | head -1`: a reader that closes stdout early must end the
//! process quietly (success, or killed by SIGPIPE like `ls | head`), never with
//! a panic and a backtrace.

mod common;
use common::repo;

use std::process::{Command, Stdio};

/// Runs `ecoshift <args>` with its stdout's read end closed before it writes.
fn run_with_closed_stdout(args: &[&str]) -> (std::process::ExitStatus, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ecoshift"))
        .arg("--root")
        .arg(repo())
        .args(args)
        .env_remove("ECOSHIFT_OUT")
        .env("RUST_BACKTRACE", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn ecoshift");
    // Close the only read end: every write to stdout now fails with EPIPE.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn assert_quiet(args: &[&str]) {
    let (status, stderr) = run_with_closed_stdout(args);
    assert!(
        !stderr.contains("panicked") && !stderr.contains("Broken pipe"),
        "`ecoshift {}` with a closed stdout wrote to stderr:\n{stderr}",
        args.join(" ")
    );
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert!(
            status.success() || status.signal() == Some(libc::SIGPIPE),
            "`ecoshift {}` with a closed stdout ended with {status}",
            args.join(" ")
        );
    }
    assert_ne!(status.code(), Some(101), "exit 101 is a panic");
}

#[test]
fn scenarios_list_into_a_closed_pipe_is_quiet() {
    assert_quiet(&["scenarios", "list"]);
}

#[test]
fn other_commands_into_a_closed_pipe_are_quiet() {
    assert_quiet(&["scenarios", "show", "paper-sumo"]);
    assert_quiet(&["fit-power", "--vehicle", "single-speed"]);
    assert_quiet(&["--help"]);
    assert_quiet(&["run", "--help"]);
}
