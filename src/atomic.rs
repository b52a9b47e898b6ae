//! Writes that must not be lost: `tempfile`'s named temporary file in the same folder,
//! synced, renamed over the target ([`tempfile::NamedTempFile::persist`]), and the folder
//! synced so the rename itself survives a power cut.

use std::fs;
use std::io::Write;
use std::path::Path;

/// The name prefix of the temporary files, `.<target>.`: [`is_leftover`] knows them.
const TEMPORARY_SUFFIX: &str = ".tmp";

/// Writes `bytes` to `path` so that a reader sees either the old file or the whole new one,
/// even after a crash or a power cut. On an error the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir)?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(TEMPORARY_SUFFIX)
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    crate::fault::before_rename();
    tmp.persist(path).map_err(|e| e.error)?;
    sync_dir(dir)
}

/// Makes the entries of `dir` (a rename, a new file) durable.
pub fn sync_dir(dir: &Path) -> std::io::Result<()> {
    // Directories cannot be opened as files on Windows; NTFS journals renames itself.
    if cfg!(unix) {
        fs::File::open(dir)?.sync_all()?;
    }
    Ok(())
}

/// Whether `name` is a temporary file [`write_atomic`] left behind when the process was
/// killed before its rename.
pub fn is_leftover(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(TEMPORARY_SUFFIX)
}

/// Removes the temporary files of atomic writes a killed process left in `dir`.
pub fn remove_leftovers(dir: &Path) -> std::io::Result<()> {
    for entry in fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_name().to_str().is_some_and(is_leftover) {
            fs::remove_file(entry.path())?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub/result.txt");
        write_atomic(&path, b"first version, longer").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let leftovers: Vec<_> = fs::read_dir(path.parent().unwrap()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "only the target file remains");
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("result.txt");
        write_atomic(&path, b"old").unwrap();
        // A directory in the way: the rename fails.
        let blocked = dir.path().join("blocked");
        fs::create_dir(&blocked).unwrap();
        fs::write(blocked.join("inside"), b"x").unwrap();
        assert!(write_atomic(&blocked, b"new").is_err());
        assert_eq!(fs::read(&path).unwrap(), b"old");
        let names: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert!(names.iter().all(|n| !is_leftover(n)), "{names:?}");
    }

    #[test]
    fn leftovers_are_recognised() {
        assert!(is_leftover(".episodes.csv.a1B2c3.tmp"));
        assert!(!is_leftover("episodes.csv"));
        assert!(!is_leftover(".gitignore"));
    }

    #[test]
    fn leftovers_of_killed_writes_are_removed_and_nothing_else() {
        let tmp = tempfile::tempdir().unwrap();
        fs::write(tmp.path().join(".best.toml.x1Y2z3.tmp"), "half").unwrap();
        fs::write(tmp.path().join("best.toml"), "whole").unwrap();
        remove_leftovers(tmp.path()).unwrap();
        let names: Vec<_> = fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["best.toml"]);
    }
}
