//! The script sandbox's paths: a script reads and writes only below its own folder and the
//! output folder, never through a symbolic link (a link in either folder could point
//! anywhere: at a system file to read, or at a file outside to overwrite), and never reads a
//! file with more than one hard link (another name of it may lie outside the folders: a hard
//! link to a system file would be read, and a reader's error messages quote its lines). Writes
//! replace a file by rename, so a hard link to a file outside keeps its old bytes and is not
//! refused.

use std::path::{Component, Path};

/// Refuses `rel` (relative, already free of `..`) below `base` when any existing component of
/// it — a folder on the way or the file itself — is a symbolic link: for a file to write.
pub fn no_links(base: &Path, rel: &Path, name: &str) -> Result<(), String> {
    walk(base, rel, name, false)
}

/// Refuses `rel` below `base` as [`no_links`] does, and also when the file itself has other
/// hard links: for a file to read.
pub fn readable(base: &Path, rel: &Path, name: &str) -> Result<(), String> {
    walk(base, rel, name, true)
}

fn walk(base: &Path, rel: &Path, name: &str, one_name: bool) -> Result<(), String> {
    let mut at = base.to_path_buf();
    for c in rel.components() {
        if let Component::Normal(part) = c {
            at.push(part);
            match std::fs::symlink_metadata(&at) {
                Ok(m) if m.file_type().is_symlink() => {
                    return Err(format!(
                        "`{name}`: {} is a symbolic link; scripts do not read or write through links (copy the file into the folder instead)",
                        at.display()
                    ))
                }
                Ok(m) if one_name && m.is_file() && links(&m) > 1 => {
                    return Err(format!(
                        "`{name}`: {} has {} hard links (another of its names may be outside the script's folders); scripts do not read or write such files (copy the file into the folder instead)",
                        at.display(),
                        links(&m)
                    ))
                }
                Ok(_) => {}
                // Nothing more exists below: nothing more to follow.
                Err(_) => return Ok(()),
            }
        }
    }
    Ok(())
}

#[cfg(unix)]
fn links(m: &std::fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(m)
}

#[cfg(not(unix))]
fn links(_: &std::fs::Metadata) -> u64 {
    1
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn links_are_refused_on_the_way_and_at_the_end() {
        let dir = std::env::temp_dir().join(format!("dasmat-paths-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("real")).unwrap();
        std::fs::write(dir.join("real/a.csv"), "x").unwrap();
        std::os::unix::fs::symlink("/etc/passwd", dir.join("passwd.csv")).unwrap();
        std::os::unix::fs::symlink(dir.join("real"), dir.join("linked")).unwrap();
        assert!(no_links(&dir, Path::new("real/a.csv"), "a").is_ok());
        assert!(no_links(&dir, Path::new("new/file.csv"), "n").is_ok());
        assert!(no_links(&dir, Path::new("passwd.csv"), "p")
            .unwrap_err()
            .contains("symbolic link"));
        assert!(no_links(&dir, Path::new("linked/a.csv"), "l")
            .unwrap_err()
            .contains("symbolic link"));
        // A hard link: both of its names are refused for reading (issue 30, item 7), not for
        // writing (a write renames a new file over the name).
        std::fs::hard_link(dir.join("real/a.csv"), dir.join("hard.csv")).unwrap();
        for n in ["hard.csv", "real/a.csv"] {
            let e = readable(&dir, Path::new(n), n).unwrap_err();
            assert!(e.contains("has 2 hard links"), "{e}");
            assert!(no_links(&dir, Path::new(n), n).is_ok());
        }
        assert!(readable(&dir, Path::new("passwd.csv"), "p")
            .unwrap_err()
            .contains("symbolic link"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
