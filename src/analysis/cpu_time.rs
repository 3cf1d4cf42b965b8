//! CPU time for the trade-off study's timing columns: the machine is shared, so
//! wall clock measures the neighbours' load as much as our own work. The
//! calling thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`) times in-process work
//! (the reference, rust-hdl); the CPU time of waited-for child processes
//! (`getrusage(RUSAGE_CHILDREN)`, user + system) times Verilator runs. Both are
//! unaffected by other processes competing for the cores (apart from cache
//! effects), unlike wall clock.

/// CPU seconds the calling thread has used.
pub fn thread_cpu() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec.
    let r = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if r != 0 {
        return 0.0;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// CPU seconds (user + system) of every terminated, waited-for child process
/// (and their waited-for descendants) of this process.
pub fn children_cpu() -> f64 {
    // SAFETY: an all-zero rusage is valid, and getrusage only writes into it.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    let r = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) };
    if r != 0 {
        return 0.0;
    }
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(ru.ru_utime) + tv(ru.ru_stime)
}

/// A stopwatch of CPU time: this thread's plus that of children waited for
/// since [`CpuClock::start`].
#[derive(Clone, Copy, Debug)]
pub struct CpuClock {
    thread: f64,
    children: f64,
}

impl CpuClock {
    pub fn start() -> Self {
        CpuClock {
            thread: thread_cpu(),
            children: children_cpu(),
        }
    }
    /// CPU seconds of this thread since `start`.
    pub fn thread(&self) -> f64 {
        thread_cpu() - self.thread
    }
    /// CPU seconds of children waited for since `start`.
    pub fn children(&self) -> f64 {
        children_cpu() - self.children
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_time_counts_work_not_sleep() {
        let c = CpuClock::start();
        std::thread::sleep(std::time::Duration::from_millis(50));
        let slept = c.thread();
        let mut x = 0u64;
        let t0 = std::time::Instant::now();
        while t0.elapsed().as_millis() < 50 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let worked = c.thread() - slept;
        assert!(slept < 0.02, "sleeping used {slept} s of CPU");
        // Spinning for 50 ms wall gets at least some CPU even on a loaded machine,
        // and never more than the wall time.
        assert!(worked > 0.001 && worked < 0.2, "{worked}");
    }

    #[test]
    fn child_time_counts_children() {
        let c = CpuClock::start();
        let st = std::process::Command::new("sh")
            .args(["-c", "i=0; while [ $i -lt 20000 ]; do i=$((i+1)); done"])
            .status()
            .unwrap();
        assert!(st.success());
        assert!(c.children() > 0.0);
    }
}
