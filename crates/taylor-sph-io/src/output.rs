//! The output directory: files appear whole or not at all, and existing results
//! are not overwritten unless asked.

use crate::BadInput;
use anyhow::Context;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A directory that results are written into, file by file, atomically.
pub struct OutputDir {
    path: PathBuf,
}

impl OutputDir {
    /// Creates `path` if needed; a non-empty directory is refused unless `force`.
    pub fn prepare(path: &Path, force: bool) -> anyhow::Result<Self> {
        if path.exists() {
            if !path.is_dir() {
                return Err(BadInput::new(format!(
                    "{}: exists and is not a directory",
                    path.display()
                ))
                .into());
            }
            let non_empty = std::fs::read_dir(path)
                .with_context(|| format!("cannot read {}", path.display()))?
                .next()
                .is_some();
            if non_empty && !force {
                let shown = path.display();
                return Err(BadInput::new(format!("{shown}: the output directory is not empty; choose another, or pass --force to replace its results"))
                .into());
            }
        } else {
            std::fs::create_dir_all(path)
                .with_context(|| format!("cannot create {}", path.display()))?;
        }
        Ok(Self {
            path: path.to_path_buf(),
        })
    }

    /// An existing directory whose files may be replaced (figures, re-derived).
    pub fn existing(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
        }
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes `name` whole: into a temporary file beside it, then renamed.
    pub fn write(&self, name: &str, bytes: &[u8]) -> anyhow::Result<()> {
        let target = self.path.join(name);
        self.written(name, bytes)?
            .persist(&target)
            .with_context(|| format!("cannot write {}", target.display()))?;
        Ok(())
    }

    /// Writes `name` whole as [`OutputDir::write`] does, the file it replaces
    /// kept as `previous` (renamed there just before): at every moment the
    /// directory holds the last whole file under one of the two names.
    pub fn write_keeping(&self, name: &str, previous: &str, bytes: &[u8]) -> anyhow::Result<()> {
        let (target, kept) = (self.path.join(name), self.path.join(previous));
        let tmp = self.written(name, bytes)?;
        if target.exists() {
            std::fs::rename(&target, &kept)
                .with_context(|| format!("cannot rename {} to {previous}", target.display()))?;
        }
        tmp.persist(&target)
            .with_context(|| format!("cannot write {}", target.display()))?;
        // The renames themselves reach the disk (a crash of the machine, not only of the run).
        #[cfg(unix)]
        std::fs::File::open(&self.path)
            .and_then(|dir| dir.sync_all())
            .with_context(|| format!("cannot sync {}", self.path.display()))?;
        Ok(())
    }

    /// `bytes` in a temporary file beside `name`, on the disk.
    fn written(&self, name: &str, bytes: &[u8]) -> anyhow::Result<tempfile::NamedTempFile> {
        let target = self.path.join(name);
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix);
        // Results are ordinary files (rw-r--r-- less the umask), not private temporaries.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o644));
        }
        let mut tmp = builder
            .tempfile_in(&self.path)
            .with_context(|| format!("cannot create a file in {}", self.path.display()))?;
        tmp.write_all(bytes)
            .and_then(|_| tmp.as_file().sync_all())
            .with_context(|| format!("cannot write {}", target.display()))?;
        Ok(tmp)
    }

    /// Removes the temporary files of `names` that a process killed while it
    /// wrote them left behind (`.{name}.*`).
    pub fn remove_temporaries(&self, names: &[&str]) -> anyhow::Result<()> {
        let entries = std::fs::read_dir(&self.path)
            .with_context(|| format!("cannot read {}", self.path.display()))?;
        for entry in entries {
            let path = entry?.path();
            let stray = path.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                names.iter().any(|name| {
                    n.strip_prefix('.')
                        .and_then(|n| n.strip_prefix(name))
                        .is_some_and(|n| n.starts_with('.'))
                })
            });
            if stray && path.is_file() {
                std::fs::remove_file(&path)
                    .with_context(|| format!("cannot remove {}", path.display()))?;
            }
        }
        Ok(())
    }

    /// Removes `name` if a previous run left it.
    pub fn remove_stale(&self, name: &str) -> anyhow::Result<()> {
        let target = self.path.join(name);
        match std::fs::remove_file(&target) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(e).with_context(|| format!("cannot remove {}", target.display()))
            }
            _ => Ok(()),
        }
    }
}
