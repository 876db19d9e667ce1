//! The memory the machine has for a new run, so that a run that cannot fit is
//! refused before it allocates anything (`taylor_sph::Checks`): a bar of 2e9
//! particles, say, would otherwise end in an allocation failure that aborts
//! the process.

/// The memory the system can give a new process without swapping (bytes): the
/// `MemAvailable` line of `/proc/meminfo`; `None` where there is no such file.
pub fn available_bytes() -> Option<f64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kilobytes: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(1024.0 * kilobytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_machine_reports_its_available_memory_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(available_bytes().is_some_and(|b| b > 0.0));
        }
    }
}
