//! Output directories: created where missing, refused where the path is something else.

use crate::error::FileError;
use std::path::Path;

/// Creates the directory `dir` and its parents where missing. A path that exists and is not a
/// directory (a file, a device such as `/dev/stdout`) is refused by name, where the system's
/// own error would say "File exists".
pub fn create_dir(dir: &Path) -> Result<(), FileError> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(FileError::NotDirectory(dir.to_path_buf())),
        Err(_) => std::fs::create_dir_all(dir).map_err(|e| FileError::io(dir, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_or_a_device_is_no_directory_and_a_missing_one_is_made() {
        let base = std::env::temp_dir().join(format!("twistcar-dirs-{}", std::process::id()));
        let nested = base.join("a").join("b");
        create_dir(&nested).unwrap();
        assert!(nested.is_dir());
        create_dir(&nested).unwrap();
        let file = base.join("f");
        std::fs::write(&file, b"x").unwrap();
        for not_dir in [file.as_path(), Path::new("/dev/null")] {
            match create_dir(not_dir) {
                Err(e @ FileError::NotDirectory(_)) => assert!(e.to_string().contains("not a directory")),
                other => panic!("{}: {other:?}", not_dir.display()),
            }
        }
        std::fs::remove_dir_all(&base).unwrap();
    }
}
