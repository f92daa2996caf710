//! The script sandbox's paths: a script reads and writes only below its own folder and the
//! output folder, and never through a symbolic link (a link in either folder could point
//! anywhere: at a system file to read, or at a file outside to overwrite).

use std::path::{Component, Path};

/// Refuses `rel` (relative, already free of `..`) below `base` when any existing component of
/// it — a folder on the way or the file itself — is a symbolic link.
pub fn no_links(base: &Path, rel: &Path, name: &str) -> Result<(), String> {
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
                Ok(_) => {}
                // Nothing more exists below: nothing more to follow.
                Err(_) => return Ok(()),
            }
        }
    }
    Ok(())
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
        let _ = std::fs::remove_dir_all(&dir);
    }
}
