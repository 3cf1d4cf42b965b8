//! Progress of a long measurement: a bar on a terminal, otherwise one line per
//! step on stderr (`tradeoff`).

use std::io::IsTerminal;
use std::time::Instant;

/// Progress: a bar on a terminal, otherwise one line per step.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    on: bool,
    step: usize,
    total: usize,
    t0: Instant,
}

impl Progress {
    pub fn new(total: usize, on: bool) -> Self {
        let bar = (on && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:30}] {pos}/{len} {msg}",
                )
                .unwrap()
                .progress_chars("=> "),
            );
            b
        });
        Progress {
            bar,
            on,
            step: 0,
            total,
            t0: Instant::now(),
        }
    }
    pub fn start(&mut self, what: &str) {
        self.step += 1;
        match &self.bar {
            Some(b) => {
                b.set_message(what.to_string());
                b.set_position((self.step - 1) as u64);
            }
            None if self.on => eprintln!(
                "tradeoff [{:>3}/{}] {:>6.1}s {what}",
                self.step,
                self.total,
                self.t0.elapsed().as_secs_f64()
            ),
            None => {}
        }
    }
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
