//! One bench at a time per experiment (and per shard): `results/<exp>/bench.lock`.
//!
//! The lock is a file created atomically (a hard link to a written temporary
//! file: it fails if the lock exists, on local filesystems and NFS), holding the holder's pid, host and process start time. A second bench
//! on the same experiment fails naming the holder. A lock whose holder is gone
//! (killed with `kill -9`, machine rebooted) is stale and taken over: the holder
//! is alive iff, on the same host, `/proc/<pid>/stat` exists, is not a zombie and
//! has the recorded start time (so a recycled pid does not keep a lock alive).
//! Locks from another host are trusted as held: their pid cannot be checked here.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

/// What the lock file says about its holder.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    pub pid: u32,
    pub host: String,
    /// Field 22 of `/proc/<pid>/stat` (clock ticks since boot), empty off Linux.
    pub start: String,
    pub command: String,
}

impl Holder {
    fn me(command: &str) -> Holder {
        let pid = std::process::id();
        Holder {
            pid,
            host: crate::table::hostname(),
            start: process_start(pid).unwrap_or_default(),
            command: command.to_owned(),
        }
    }

    /// Whether the holder still runs (see the module docs).
    pub fn is_alive(&self) -> bool {
        if self.host != crate::table::hostname() {
            return true;
        }
        match process_start(self.pid) {
            Some(start) => self.start.is_empty() || start == self.start,
            None => false,
        }
    }
}

/// Start time of a live (non-zombie) process, `None` if there is none.
fn process_start(pid: u32) -> Option<String> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) may hold spaces and parentheses: split after its last ')'.
    let rest = &stat[stat.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3 (state); the start time is field 22.
    if fields.first() == Some(&"Z") || fields.first() == Some(&"X") {
        return None;
    }
    fields.get(19).map(|s| (*s).to_owned())
}

/// A held lock; the file is removed when this is dropped.
#[derive(Debug)]
pub struct BenchLock {
    path: PathBuf,
}

/// The lock of a bench (`results/<exp>/bench.lock`) or of one shard of it
/// (`results/<exp>/shards/K-of-N.lock`: shards of one experiment run side by side).
pub fn lock_path(results: &Path, shard: Option<crate::shard::Shard>) -> PathBuf {
    match shard {
        None => results.join("bench.lock"),
        Some(s) => results
            .join("shards")
            .join(format!("{}-of-{}.lock", s.index, s.count)),
    }
}

impl BenchLock {
    /// Takes the lock at `path` for `command` (a description for the error others see).
    pub fn acquire(path: &Path, command: &str) -> Result<BenchLock> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let me = Holder::me(command);
        // The lock appears with its content in one step (a hard link to a written
        // temporary file), so no other bench ever reads a half-written lock.
        let tmp = path.with_file_name(format!(
            "{}.{}.{}.tmp",
            path.file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("bench.lock"),
            me.host,
            me.pid
        ));
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("creating the lock {}", tmp.display()))?;
        f.write_all(serde_json::to_string_pretty(&me)?.as_bytes())
            .and_then(|_| f.sync_all())
            .with_context(|| format!("writing the lock {}", tmp.display()))?;
        drop(f);
        let linked = Self::link(&tmp, path);
        let _ = std::fs::remove_file(&tmp);
        linked
    }

    fn link(tmp: &Path, path: &Path) -> Result<BenchLock> {
        // Two attempts: the second after removing a stale lock.
        for _ in 0..2 {
            match std::fs::hard_link(tmp, path) {
                Ok(()) => {
                    return Ok(BenchLock {
                        path: path.to_owned(),
                    })
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    match read_holder(path) {
                        Some(h) if h.is_alive() => bail!(
                            "{} is locked by pid {} on {} (`{}`): another bench is running on this experiment; wait for it, or remove the lock if that process is gone",
                            path.display(),
                            h.pid,
                            h.host,
                            h.command
                        ),
                        stale => {
                            // A dead holder, or an unreadable lock (written by hand or
                            // damaged): take it over.
                            tracing::warn!(
                                lock = %path.display(),
                                holder = ?stale,
                                "removing a stale bench lock"
                            );
                            match std::fs::remove_file(path) {
                                Ok(()) => {}
                                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                                Err(e) => {
                                    return Err(e).with_context(|| {
                                        format!("removing the stale lock {}", path.display())
                                    })
                                }
                            }
                        }
                    }
                }
                Err(e) => {
                    return Err(e).with_context(|| format!("creating the lock {}", path.display()))
                }
            }
        }
        bail!(
            "{}: another process took the lock while a stale one was removed; try again",
            path.display()
        )
    }
}

/// The holder recorded in a lock file, if it can be read.
pub fn read_holder(path: &Path) -> Option<Holder> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

impl Drop for BenchLock {
    fn drop(&mut self) {
        // Only remove our own lock: a stale-lock takeover by another process must not
        // lose its lock to us.
        if read_holder(&self.path).is_some_and(|h| h.pid == std::process::id()) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory, removed when the guard drops.
    fn dir(name: &str) -> tempfile::TempDir {
        tempfile::Builder::new()
            .prefix(&format!("ecoshift-lock-{name}-"))
            .tempdir()
            .unwrap()
    }

    #[test]
    fn a_second_holder_is_refused_naming_the_pid() {
        let d = dir("second");
        let p = d.path().join("sub").join("bench.lock");
        let held = BenchLock::acquire(&p, "bench quick").unwrap();
        let err = BenchLock::acquire(&p, "bench quick")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(&format!("pid {}", std::process::id())),
            "{err}"
        );
        assert!(err.contains("bench.lock"), "{err}");
        drop(held);
        assert!(!p.exists(), "the lock is removed on drop");
        BenchLock::acquire(&p, "bench quick").unwrap();
    }

    #[test]
    fn stale_locks_from_dead_pids_or_torn_files_are_taken_over() {
        let d = dir("stale");
        let p = d.path().join("bench.lock");
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        // A child that has exited and been reaped: its pid is dead.
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        child.wait().unwrap();
        let dead = Holder {
            pid,
            host: crate::table::hostname(),
            start: "1".into(),
            command: "bench quick".into(),
        };
        assert!(!dead.is_alive());
        std::fs::write(&p, serde_json::to_string(&dead).unwrap()).unwrap();
        let lock = BenchLock::acquire(&p, "bench quick").unwrap();
        assert_eq!(read_holder(&p).unwrap().pid, std::process::id());
        drop(lock);
        // A lock cut short while being written.
        std::fs::write(&p, "{\"pid\": 12").unwrap();
        BenchLock::acquire(&p, "bench quick").unwrap();
    }

    #[test]
    fn a_recycled_pid_with_another_start_time_is_not_the_holder() {
        let mut h = Holder::me("x");
        assert!(h.is_alive());
        h.start = "0".into();
        assert!(!h.is_alive());
    }
}
