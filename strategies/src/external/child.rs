//! The controller's process: spawned with piped stdin/stdout/stderr, read by two
//! threads so the harness can wait for a reply with a timeout (a hung child must
//! not hang the run) and so a chatty stderr can never fill its pipe and block
//! the child.

use crate::error::Error;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// At most this much of the child's stderr is kept (the start; a note marks the cut).
const STDERR_CAP: usize = 8 << 20;
/// A reply line longer than this is a protocol error, not an allocation.
const LINE_CAP: usize = 64 << 20;

/// What waiting for a line gave.
pub enum Received {
    Line(String),
    /// Nothing within the timeout.
    Timeout,
    /// stdout closed (the child exited or closed it), or a line that is not UTF-8
    /// or too long: the reason.
    Closed(String),
}

pub struct ControllerProcess {
    /// The argv as one string, for messages.
    pub command: String,
    child: std::process::Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<Result<String, String>>,
    stderr: Arc<Mutex<Vec<u8>>>,
    stderr_reader: Option<std::thread::JoinHandle<()>>,
}

impl ControllerProcess {
    pub fn spawn(
        argv: &[String],
        cwd: Option<&PathBuf>,
        env: &std::collections::BTreeMap<String, String>,
    ) -> Result<Self, Error> {
        let command = argv.join(" ");
        let mut cmd = Command::new(&argv[0]);
        cmd.args(&argv[1..])
            .envs(env)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        if let Some(dir) = cwd {
            cmd.current_dir(dir);
        }
        let mut child = cmd.spawn().map_err(|e| {
            let wd = cwd.map_or_else(|| ".".into(), |d| d.display().to_string());
            Error::External(format!(
                "controller `{command}` could not be started (working directory {wd}): {e}"
            ))
        })?;
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().expect("stdout is piped");
        let mut err_pipe = child.stderr.take().expect("stderr is piped");
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut buf = Vec::new();
                match (&mut r).take(LINE_CAP as u64).read_until(b'\n', &mut buf) {
                    Ok(0) => return,
                    Ok(_) if buf.last() != Some(&b'\n') && buf.len() >= LINE_CAP => {
                        let _ = tx.send(Err(format!("a line longer than {LINE_CAP} bytes")));
                        return;
                    }
                    Ok(_) => {
                        let line = String::from_utf8(buf)
                            .map(|s| s.trim_end_matches(['\n', '\r']).to_owned())
                            .map_err(|_| "a line that is not UTF-8".to_owned());
                        let stop = line.is_err();
                        if tx.send(line).is_err() || stop {
                            return;
                        }
                    }
                    Err(e) => {
                        let _ = tx.send(Err(format!("reading its stdout failed: {e}")));
                        return;
                    }
                }
            }
        });
        let stderr = Arc::new(Mutex::new(Vec::new()));
        let sink = stderr.clone();
        let stderr_reader = std::thread::spawn(move || {
            let mut chunk = [0u8; 8192];
            while let Ok(n @ 1..) = err_pipe.read(&mut chunk) {
                let mut kept = sink.lock().unwrap_or_else(|p| p.into_inner());
                let room = STDERR_CAP.saturating_sub(kept.len());
                kept.extend_from_slice(&chunk[..n.min(room)]);
            }
        });
        Ok(ControllerProcess {
            command,
            child,
            stdin,
            lines,
            stderr,
            stderr_reader: Some(stderr_reader),
        })
    }

    /// Write one line (a `\n` is appended) and flush.
    pub fn send(&mut self, line: &str) -> Result<(), Error> {
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| Error::External("its stdin is closed".into()))?;
        stdin
            .write_all(line.as_bytes())
            .and_then(|()| stdin.write_all(b"\n"))
            .and_then(|()| stdin.flush())
            .map_err(|e| Error::External(format!("writing to its stdin failed ({e})")))
    }

    pub fn recv(&mut self, timeout: Duration) -> Received {
        match self.lines.recv_timeout(timeout) {
            Ok(Ok(line)) => Received::Line(line),
            Ok(Err(why)) => Received::Closed(why),
            Err(RecvTimeoutError::Timeout) => Received::Timeout,
            Err(RecvTimeoutError::Disconnected) => Received::Closed("it closed its stdout".into()),
        }
    }

    /// The exit status if the child has exited within `wait`.
    pub fn exited_within(&mut self, wait: Duration) -> Option<ExitStatus> {
        let t0 = Instant::now();
        loop {
            match self.child.try_wait() {
                Ok(Some(s)) => return Some(s),
                Ok(None) if t0.elapsed() < wait => std::thread::sleep(Duration::from_millis(5)),
                _ => return None,
            }
        }
    }

    /// Close stdin, give the child `grace` to exit, then kill it; its exit status.
    pub fn stop(&mut self, grace: Duration) -> Option<ExitStatus> {
        self.stdin = None;
        let status = self.exited_within(grace).or_else(|| {
            let _ = self.child.kill();
            self.child.wait().ok()
        });
        if let Some(h) = self.stderr_reader.take() {
            let _ = h.join();
        }
        status
    }

    /// Everything kept of the child's stderr so far.
    pub fn stderr(&self) -> Vec<u8> {
        let kept = self.stderr.lock().unwrap_or_else(|p| p.into_inner());
        let mut out = kept.clone();
        if out.len() >= STDERR_CAP {
            out.extend_from_slice(b"\n[ecoshift: stderr cut at 8 MiB]\n");
        }
        out
    }

    /// The last `n` lines of stderr, for error messages.
    pub fn stderr_tail(&self, n: usize) -> String {
        let text = String::from_utf8_lossy(&self.stderr()).into_owned();
        let lines: Vec<&str> = text.lines().collect();
        lines[lines.len().saturating_sub(n)..].join("\n")
    }
}

impl Drop for ControllerProcess {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}
