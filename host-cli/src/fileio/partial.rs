//! The file a streamed result is written to while it grows: `NAME.partial` beside `NAME`,
//! renamed to `NAME` when the result is complete, and left as it is by a killed run (readable
//! up to its last whole record).
//!
//! Its name is fixed (a user, `dasmat view` and `dasmat replay --partial` look for it), so it
//! cannot be made unguessable like an atomic write's temporary file. Instead an existing file of
//! that name is never written into:
//!
//! - the run's file is new: created exclusively under a random name beside it (`O_EXCL`), and
//!   locked (`flock`, exclusive) before it gets the name by a rename;
//! - what had the name is looked at without following a link (`O_NOFOLLOW`) or waiting on a
//!   FIFO (`O_NONBLOCK`): a link, a FIFO, a folder or a file with other hard links is refused,
//!   and a file another run holds the lock of is refused ("another run is streaming into …");
//!   a killed run's file (unlocked) loses its name to the new one;
//! - the lock is held until the file has been renamed to its result's name, and before that
//!   rename the partial name is checked to still be this run's file: a file removed or replaced
//!   by another program meanwhile is reported, never renamed into place as this run's.
//!
//! Why `flock` through `libc` and not a crate: std's `File::try_lock` needs Rust 1.89, above the
//! workspace's `rust-version`, and `fs4` 1.0's methods have std's names, which std's own
//! shadow (`docs/design-notes.md`, *Temporary and partial files*).

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A streamed result's `NAME.partial`, held by this run ([`PartialFile::create`]).
pub struct PartialFile {
    file: File,
    partial: PathBuf,
    path: PathBuf,
    placed: bool,
}

impl PartialFile {
    /// Creates (or takes over a killed run's) `NAME.partial` for the result `path`, empty and
    /// locked by this run; creates the folder. Refuses a link, a file with other names, a
    /// partial file another run is writing, and a `path` that is not a regular file (a
    /// streamed result is renamed over it).
    pub fn create(path: &Path) -> Result<Self, String> {
        let partial = super::partial_path(path);
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| {
                format!(
                    "cannot write {}: cannot create the folder {}: {e}",
                    path.display(),
                    dir.display()
                )
            })?;
        }
        if let Ok(m) = std::fs::symlink_metadata(path) {
            if !(m.is_file() || m.file_type().is_symlink()) {
                return Err(format!(
                    "cannot write {}: it is {}, and a streamed result is written beside it and renamed over it: name a regular file",
                    path.display(),
                    super::kind_of(&m)
                ));
            }
        }
        let cannot = |e: std::io::Error| format!("cannot create {}: {e}", partial.display());
        // Our own file first, new (random name, O_EXCL) and locked before it has the name.
        let tmp = super::temp_beside(&partial, "").map_err(cannot)?;
        if !try_lock(tmp.as_file()).map_err(cannot)? {
            return Err(format!("cannot lock a new file beside {}", partial.display()));
        }
        // What has the name now: nothing, or a killed run's file to replace. It is never
        // written into: a link, a FIFO, a file with other names or one a live run holds is
        // refused, and a stale one only loses its name to ours (a rename).
        match open(&partial) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(refusal(&partial, e)),
            Ok(old) => {
                let meta = old.metadata().map_err(cannot)?;
                if !meta.is_file() {
                    return Err(format!(
                        "cannot create {}: it exists and is {}; remove it, or write to another name",
                        partial.display(),
                        super::kind_of(&meta)
                    ));
                }
                if links(&meta) > 1 {
                    return Err(format!(
                        "cannot create {}: it exists with {} hard links (it may be a file elsewhere); remove it, or write to another name",
                        partial.display(),
                        links(&meta)
                    ));
                }
                if !try_lock(&old).map_err(cannot)? {
                    return Err(format!(
                        "cannot write {}: another run is streaming into {} now; wait for it to end, or write to another name",
                        path.display(),
                        partial.display()
                    ));
                }
            }
        }
        let file = tmp.persist(&partial).map_err(|e| cannot(e.error))?;
        Ok(Self {
            file,
            partial,
            path: path.to_path_buf(),
            placed: false,
        })
    }

    /// `NAME.partial`.
    pub fn partial(&self) -> &Path {
        &self.partial
    }

    /// `NAME`, the result's name once placed.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes what was written to disk and renames the file to its name (once; later calls
    /// only flush). The lock is held until the file is dropped.
    pub fn place(&mut self) -> Result<(), String> {
        self.file
            .sync_all()
            .map_err(|e| format!("cannot write {}: {e}", self.partial.display()))?;
        if !self.placed {
            let meta = self
                .file
                .metadata()
                .map_err(|e| format!("cannot write {}: {e}", self.partial.display()))?;
            if !same_file(&self.partial, &meta) {
                return Err(format!(
                    "{} was removed or replaced by another program while this run wrote it: this run's samples are not in place (nothing was renamed to {})",
                    self.partial.display(),
                    self.path.display()
                ));
            }
            std::fs::rename(&self.partial, &self.path).map_err(|e| {
                format!(
                    "cannot rename {} to {}: {e}",
                    self.partial.display(),
                    self.path.display()
                )
            })?;
            self.placed = true;
        }
        Ok(())
    }
}

impl Write for PartialFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

fn refusal(partial: &Path, e: std::io::Error) -> String {
    if is_loop(&e) {
        format!(
            "cannot create {}: it is a symbolic link, and a streamed result is never written through one; remove it",
            partial.display()
        )
    } else {
        format!("cannot open {}: {e}", partial.display())
    }
}

/// Opens what has the partial name, to look at it and lock it: not through a link
/// (`O_NOFOLLOW`), and without waiting for a reader if it is a FIFO (`O_NONBLOCK`), read-only
/// (it is never written into).
#[cfg(unix)]
fn open(path: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_CLOEXEC)
        .open(path)
}

#[cfg(not(unix))]
fn open(path: &Path) -> std::io::Result<File> {
    std::fs::OpenOptions::new().read(true).open(path)
}

#[cfg(unix)]
fn is_loop(e: &std::io::Error) -> bool {
    e.raw_os_error() == Some(libc::ELOOP)
}

#[cfg(not(unix))]
fn is_loop(_: &std::io::Error) -> bool {
    false
}

#[cfg(unix)]
fn links(m: &std::fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(m)
}

#[cfg(not(unix))]
fn links(_: &std::fs::Metadata) -> u64 {
    1
}

/// Takes the exclusive advisory lock without waiting: false when another holds it.
#[cfg(unix)]
fn try_lock(f: &File) -> std::io::Result<bool> {
    use std::os::unix::io::AsRawFd;
    // SAFETY: `flock` on a descriptor this `File` owns and keeps open; no memory is passed.
    let r = unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    if r == 0 {
        return Ok(true);
    }
    let e = std::io::Error::last_os_error();
    if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
        Ok(false)
    } else {
        Err(e)
    }
}

#[cfg(not(unix))]
fn try_lock(_: &File) -> std::io::Result<bool> {
    Ok(true)
}

/// Whether `path` (not followed) is still the file of `meta`.
#[cfg(unix)]
fn same_file(path: &Path, meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    std::fs::symlink_metadata(path).is_ok_and(|m| m.dev() == meta.dev() && m.ino() == meta.ino())
}

#[cfg(not(unix))]
fn same_file(path: &Path, _: &std::fs::Metadata) -> bool {
    path.exists()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("dasmat-partial-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A link planted under the partial name is refused and the file it points to is left
    /// as it was (issue 30, item 6).
    #[test]
    fn a_link_under_the_partial_name_is_never_written_through() {
        let d = scratch("link");
        let victim = d.join("victim.txt");
        std::fs::write(&victim, "keep me").unwrap();
        std::os::unix::fs::symlink(&victim, d.join("rec.csv.partial")).unwrap();
        let err = PartialFile::create(&d.join("rec.csv")).err().unwrap();
        assert!(err.contains("symbolic link"), "{err}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
        // A hard link to a file elsewhere: refused too.
        std::fs::remove_file(d.join("rec.csv.partial")).unwrap();
        std::fs::hard_link(&victim, d.join("rec.csv.partial")).unwrap();
        let err = PartialFile::create(&d.join("rec.csv")).err().unwrap();
        assert!(err.contains("2 hard links"), "{err}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
        let _ = std::fs::remove_dir_all(&d);
    }

    /// Two runs streaming to one name: the second is refused while the first writes; after
    /// the first has placed its file, a new run starts a fresh partial file and leaves the
    /// placed one whole (issue 30, item 8). A killed run's partial file (no lock) is taken over.
    #[test]
    fn one_run_at_a_time_streams_to_a_name() {
        let d = scratch("two");
        let path = d.join("rec.csv");
        let mut a = PartialFile::create(&path).unwrap();
        a.write_all(b"first run\n").unwrap();
        let err = PartialFile::create(&path).err().unwrap();
        assert!(err.contains("another run is streaming"), "{err}");
        a.place().unwrap();
        let mut b = PartialFile::create(&path).unwrap();
        b.write_all(b"second").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "first run\n");
        drop(a);
        drop(b); // as if killed: the partial file stays, unlocked
        assert_eq!(std::fs::read_to_string(d.join("rec.csv.partial")).unwrap(), "second");
        let mut c = PartialFile::create(&path).unwrap();
        c.write_all(b"third\n").unwrap();
        c.place().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "third\n");
        assert!(!d.join("rec.csv.partial").exists());
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A result named onto a FIFO or a folder is refused before anything is written.
    #[test]
    fn a_result_onto_a_special_file_is_refused() {
        let d = scratch("fifo");
        let fifo = d.join("pipe.csv");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let err = PartialFile::create(&fifo).err().unwrap();
        assert!(err.contains("a FIFO"), "{err}");
        let err = PartialFile::create(&d).err().unwrap();
        assert!(err.contains("a folder"), "{err}");
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A FIFO under the partial name is refused at once, not waited on (red-team review); a
    /// partial file removed while its run writes is reported at the end, and nothing of that
    /// run is renamed into place.
    #[test]
    fn a_fifo_is_refused_and_a_removed_partial_file_is_reported() {
        let d = scratch("fifo_partial");
        let path = d.join("rec.csv");
        let c = std::ffi::CString::new(d.join("rec.csv.partial").to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let err = PartialFile::create(&path).err().unwrap();
        assert!(err.contains("is a FIFO"), "{err}");
        std::fs::remove_file(d.join("rec.csv.partial")).unwrap();
        let mut a = PartialFile::create(&path).unwrap();
        a.write_all(b"a's rows\n").unwrap();
        std::fs::remove_file(d.join("rec.csv.partial")).unwrap();
        let mut b = PartialFile::create(&path).unwrap();
        b.write_all(b"b's rows\n").unwrap();
        let err = a.place().err().unwrap();
        assert!(err.contains("was removed or replaced"), "{err}");
        assert!(!path.exists());
        b.place().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "b's rows\n");
        let _ = std::fs::remove_dir_all(&d);
    }
}
