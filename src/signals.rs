//! Ctrl-C and SIGTERM as a flag: long commands check it between pieces of work, stop, and
//! leave their output directory as it was (see `mothnav_harness::output`).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// A flag that SIGINT and SIGTERM set. A second signal of either kind ends the process at once
/// (exit status 1; the hidden staging directory it leaves is removed by the next run).
pub fn interrupted() -> anyhow::Result<Arc<AtomicBool>> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let flag = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        // Registered first, so it sees the flag as the previous signal left it.
        signal_hook::flag::register_conditional_shutdown(signal, 1, Arc::clone(&flag))?;
        signal_hook::flag::register(signal, Arc::clone(&flag))?;
    }
    Ok(flag)
}
