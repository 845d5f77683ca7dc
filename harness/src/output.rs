//! Writing a command's output files all or nothing.
//!
//! Files are written under temporary names and renamed into place only when every one of them
//! is complete, so a failed run leaves no half-written `tracks.csv` behind.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A set of output files in one directory that appear together on [`Staged::commit`].
#[derive(Debug)]
pub struct Staged {
    dir: PathBuf,
    pending: Vec<(PathBuf, PathBuf)>,
}

impl Staged {
    /// Prepares `dir` (created if missing) for output.
    pub fn new(dir: &Path) -> io::Result<Self> {
        fs::create_dir_all(dir).map_err(|e| {
            io::Error::new(
                e.kind(),
                format!("cannot create output directory {}: {e}", dir.display()),
            )
        })?;
        Ok(Self {
            dir: dir.to_path_buf(),
            pending: Vec::new(),
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Writes file `name` (relative to the directory, sub-directories allowed) through `write`.
    pub fn write_with(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> io::Result<()> {
        let final_path = self.dir.join(name);
        if let Some(parent) = final_path.parent() {
            fs::create_dir_all(parent)?;
        }
        let tmp_path = tmp_name(&final_path);
        let file = File::create(&tmp_path).map_err(|e| {
            io::Error::new(
                e.kind(),
                format!("cannot create {}: {e}", tmp_path.display()),
            )
        })?;
        let mut w = BufWriter::new(file);
        let result = write(&mut w).and_then(|()| w.flush());
        if let Err(e) = result {
            let _ = fs::remove_file(&tmp_path);
            return Err(e);
        }
        self.pending.push((tmp_path, final_path));
        Ok(())
    }

    /// Writes file `name` with the given bytes.
    pub fn write_bytes(&mut self, name: &str, bytes: &[u8]) -> io::Result<()> {
        self.write_with(name, |w| w.write_all(bytes))
    }

    /// Moves every staged file into place.
    pub fn commit(mut self) -> io::Result<Vec<PathBuf>> {
        let pending = std::mem::take(&mut self.pending);
        let mut done = Vec::with_capacity(pending.len());
        for (tmp, fin) in pending {
            fs::rename(&tmp, &fin)?;
            done.push(fin);
        }
        Ok(done)
    }
}

impl Drop for Staged {
    /// An uncommitted stage removes its temporary files.
    fn drop(&mut self) {
        for (tmp, _) in &self.pending {
            let _ = fs::remove_file(tmp);
        }
    }
}

fn tmp_name(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_appears_until_commit_and_dropping_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        {
            let mut s = Staged::new(dir.path()).unwrap();
            s.write_bytes("a.csv", b"x").unwrap();
            assert!(!dir.path().join("a.csv").exists());
        }
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        let mut s = Staged::new(dir.path()).unwrap();
        s.write_bytes("a.csv", b"x").unwrap();
        s.write_bytes("figures/b.svg", b"y").unwrap();
        s.commit().unwrap();
        assert_eq!(fs::read(dir.path().join("a.csv")).unwrap(), b"x");
        assert_eq!(fs::read(dir.path().join("figures/b.svg")).unwrap(), b"y");
    }

    #[test]
    fn a_failed_writer_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let mut s = Staged::new(dir.path()).unwrap();
        let err = s.write_with("a.csv", |_| Err(io::Error::other("boom")));
        assert!(err.is_err());
        drop(s);
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
