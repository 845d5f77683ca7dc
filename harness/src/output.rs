//! Writing a command's output files all or nothing.
//!
//! Files are written into a hidden staging directory inside the output directory,
//! `DIR/.mothnav-staging-<pid>/`, and moved into place only when every one of them is complete
//! ([`Staged::commit`]). Until then DIR holds none of the new files: a failed run removes the
//! staging directory when its [`Staged`] is dropped, and a run that was killed outright leaves
//! only the hidden directory, which the next run in DIR removes.
//!
//! The commit first moves any existing file of the same name aside (into the staging
//! directory), then moves the new files in. If a rename fails half-way, the new files already
//! moved are taken out again and the old ones put back, so DIR never holds a mix of old and new
//! outputs. (Only a crash of the machine in the middle of the renames — a few system calls —
//! can leave a mix; the old files are then still in the staging directory.)

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Prefix of the staging directories' names.
const STAGING_PREFIX: &str = ".mothnav-staging-";

/// A set of output files in one directory that appear together on [`Staged::commit`].
#[derive(Debug)]
pub struct Staged {
    dir: PathBuf,
    staging: PathBuf,
    /// Relative names of the staged files, in the order they were written.
    names: Vec<String>,
}

impl Staged {
    /// Prepares `dir` (created if missing) for output; removes the staging directories that
    /// earlier runs, no longer running, left behind.
    pub fn new(dir: &Path) -> io::Result<Self> {
        let context = |what: &str, path: &Path, e: io::Error| {
            io::Error::new(e.kind(), format!("cannot {what} {}: {e}", path.display()))
        };
        fs::create_dir_all(dir).map_err(|e| context("create output directory", dir, e))?;
        remove_stale_staging(dir);
        let staging = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(|e| context("remove", &staging, e))?;
        }
        fs::create_dir(&staging).map_err(|e| context("create", &staging, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            names: Vec::new(),
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Creates staged file `name` (relative to the directory, sub-directories allowed) for
    /// writing piece by piece; it appears in the directory on [`Staged::commit`].
    pub fn create(&mut self, name: &str) -> io::Result<BufWriter<File>> {
        if Path::new(name).is_absolute() || name.split('/').any(|p| p == ".." || p.is_empty()) {
            return Err(io::Error::other(format!(
                "`{name}` is not a plain relative file name"
            )));
        }
        if self.names.iter().any(|n| n == name) {
            return Err(io::Error::other(format!("`{name}` is staged twice")));
        }
        let path = self.staging.join(name);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent)?;
        }
        let file = File::create(&path).map_err(|e| {
            io::Error::new(e.kind(), format!("cannot create {}: {e}", path.display()))
        })?;
        self.names.push(name.to_string());
        Ok(BufWriter::with_capacity(1 << 16, file))
    }

    /// Writes file `name` through `write`.
    pub fn write_with(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut (dyn Write + Send)) -> io::Result<()>,
    ) -> io::Result<()> {
        let mut w = self.create(name)?;
        write(&mut w)?;
        w.flush()
    }

    /// Writes file `name` with the given bytes.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> io::Result<()> {
        self.write_with(name, |w| w.write_all(bytes))
    }

    /// Writes `table` as `stem.csv` or `stem.parquet`.
    pub fn write_table(
        &mut self,
        format: crate::table::Format,
        stem: &str,
        table: &crate::table::Table,
    ) -> io::Result<()> {
        self.write_with(&format.file_name(stem), |w| table.write(format, w))
    }

    /// Moves every staged file into place, replacing older files of the same names.
    pub fn commit(self) -> io::Result<Vec<PathBuf>> {
        self.commit_with(&mut |from, to| fs::rename(from, to))
    }

    /// [`Staged::commit`] with the rename operation given (tests inject failures here).
    fn commit_with(
        self,
        rename: &mut dyn FnMut(&Path, &Path) -> io::Result<()>,
    ) -> io::Result<Vec<PathBuf>> {
        let old = self.staging.join(".old");
        let targets: Vec<PathBuf> = self.names.iter().map(|n| self.dir.join(n)).collect();
        // 1. Move the files being replaced aside.
        let mut aside: Vec<(PathBuf, PathBuf)> = Vec::new();
        for (name, target) in self.names.iter().zip(&targets) {
            if target.is_file() {
                let keep = old.join(name);
                let moved = keep
                    .parent()
                    .map_or(Ok(()), fs::create_dir_all)
                    .and_then(|()| rename(target, &keep));
                if let Err(e) = moved {
                    restore(&aside, &[], rename);
                    return Err(failed(target, e));
                }
                aside.push((keep, target.clone()));
            }
        }
        // 2. Move the new files in; on failure take them out and put the old ones back.
        let mut placed: Vec<(PathBuf, PathBuf)> = Vec::new();
        for (name, target) in self.names.iter().zip(&targets) {
            let staged = self.staging.join(name);
            let moved = target
                .parent()
                .map_or(Ok(()), fs::create_dir_all)
                .and_then(|()| rename(&staged, target));
            if let Err(e) = moved {
                restore(&aside, &placed, rename);
                return Err(failed(target, e));
            }
            placed.push((staged, target.clone()));
        }
        Ok(targets)
    }
}

/// Undoes a partial commit: the new files in `placed` go back to the staging directory, the
/// old files in `aside` back into place.
fn restore(
    aside: &[(PathBuf, PathBuf)],
    placed: &[(PathBuf, PathBuf)],
    rename: &mut dyn FnMut(&Path, &Path) -> io::Result<()>,
) {
    for (staged, target) in placed.iter().rev() {
        if rename(target, staged).is_err() {
            let _ = fs::remove_file(target);
        }
    }
    for (keep, target) in aside.iter().rev() {
        let _ = rename(keep, target);
    }
}

fn failed(target: &Path, e: io::Error) -> io::Error {
    io::Error::new(
        e.kind(),
        format!(
            "cannot move {} into place ({e}); the directory is as it was before the run",
            target.display()
        ),
    )
}

impl Drop for Staged {
    /// Removes the staging directory: the new files of an uncommitted stage, the replaced files
    /// of a committed one.
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.staging);
    }
}

/// Removes `DIR/.mothnav-staging-<pid>` directories of processes that no longer run.
fn remove_stale_staging(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(STAGING_PREFIX))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !process_running(pid) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
}

/// Whether process `pid` runs (on Linux, from /proc; elsewhere assumed not to).
fn process_running(pid: u32) -> bool {
    Path::new("/proc").join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn nothing_appears_until_commit_and_dropping_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        {
            let mut s = Staged::new(dir.path()).unwrap();
            s.write_bytes("a.csv", b"x").unwrap();
            assert!(!dir.path().join("a.csv").exists());
        }
        assert!(entries(dir.path()).is_empty());
        let mut s = Staged::new(dir.path()).unwrap();
        s.write_bytes("a.csv", b"x").unwrap();
        s.write_bytes("figures/b.svg", b"y").unwrap();
        s.commit().unwrap();
        assert_eq!(fs::read(dir.path().join("a.csv")).unwrap(), b"x");
        assert_eq!(fs::read(dir.path().join("figures/b.svg")).unwrap(), b"y");
        assert_eq!(entries(dir.path()), ["a.csv", "figures"]);
    }

    #[test]
    fn a_failed_writer_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = Staged::new(dir.path()).unwrap();
        let err = s.write_with("a.csv", |_| Err(io::Error::other("boom")));
        assert!(err.is_err());
        drop(s);
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn a_rename_failing_half_way_leaves_the_old_files() {
        let dir = tempfile::tempdir().unwrap();
        for (name, text) in [("a.csv", "old a"), ("b.csv", "old b")] {
            fs::write(dir.path().join(name), text).unwrap();
        }
        // Every rename of the commit, counted; the k-th one fails.
        for fail_at in 0..7 {
            let mut s = Staged::new(dir.path()).unwrap();
            for name in ["a.csv", "b.csv", "c.csv"] {
                s.write_bytes(name, format!("new {name}").as_bytes())
                    .unwrap();
            }
            let mut calls = 0;
            let result = s.commit_with(&mut |from, to| {
                calls += 1;
                if calls == fail_at + 1 {
                    Err(io::Error::other("injected"))
                } else {
                    fs::rename(from, to)
                }
            });
            // Two moves aside and three moves in: failures at 0..5 abort, later ones undo.
            if fail_at < 5 {
                let e = result.unwrap_err().to_string();
                assert!(e.contains("as it was before"), "{e}");
                assert_eq!(entries(dir.path()), ["a.csv", "b.csv"], "fail at {fail_at}");
                assert_eq!(
                    fs::read_to_string(dir.path().join("a.csv")).unwrap(),
                    "old a"
                );
                assert_eq!(
                    fs::read_to_string(dir.path().join("b.csv")).unwrap(),
                    "old b"
                );
            } else {
                result.unwrap();
                assert_eq!(
                    fs::read_to_string(dir.path().join("c.csv")).unwrap(),
                    "new c.csv"
                );
                // Put the old state back for the next round.
                for name in ["a.csv", "b.csv"] {
                    fs::write(dir.path().join(name), format!("old {}", &name[..1])).unwrap();
                }
                fs::remove_file(dir.path().join("c.csv")).unwrap();
            }
        }
    }

    #[test]
    fn the_next_run_removes_a_dead_runs_staging_directory() {
        let dir = tempfile::tempdir().unwrap();
        // No process has pid 4194304 + 1 (above Linux's pid_max).
        let stale = dir.path().join(format!("{STAGING_PREFIX}4194305"));
        fs::create_dir_all(stale.join("figures")).unwrap();
        fs::write(stale.join("tracks.csv"), "partial").unwrap();
        let s = Staged::new(dir.path()).unwrap();
        assert!(!stale.exists());
        drop(s);
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn names_leaving_the_directory_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = Staged::new(dir.path()).unwrap();
        for name in ["../x.csv", "/tmp/x.csv", "a//b.csv"] {
            assert!(s.create(name).is_err(), "{name}");
        }
        s.write_bytes("a.csv", b"1").unwrap();
        assert!(s.write_bytes("a.csv", b"2").is_err());
    }
}
