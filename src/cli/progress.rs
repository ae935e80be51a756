use hfriq::env::Terminal;
use hfriq::run::{EpisodeRecord, Observer, RunSummary};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar on stderr and a short line per episode (on stdout, or stderr when stdout
/// carries JSONL).
pub struct ProgressObserver {
    bar: ProgressBar,
    lines_to_stderr: bool,
    quiet: bool,
    terminal_mark: &'static str,
    /// The first failure to write a line to stdout; no line is written after it.
    failure: Option<std::io::Error>,
}

impl ProgressObserver {
    pub fn new(max_episodes: usize, lines_to_stderr: bool, quiet: bool, terminal: Terminal) -> Self {
        let terminal_mark = match terminal {
            Terminal::Goal => "  goal",
            Terminal::Failure => "  failed",
            Terminal::Never | Terminal::Upright => "  terminated",
        };
        let bar = ProgressBar::with_draw_target(Some(max_episodes as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{spinner} episode {pos}/{len} {msg} [{elapsed_precise}]")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self { bar, lines_to_stderr, quiet, terminal_mark, failure: None }
    }

    /// What went wrong writing to stdout, if anything (a closed pipe, a full disk).
    pub fn take_failure(&mut self) -> Option<std::io::Error> {
        self.failure.take()
    }

    /// An episode's line: not with `-q`.
    fn say(&mut self, line: &str) {
        if !self.quiet {
            self.tell(line);
        }
    }

    /// A line that `-q` keeps (the summary).
    fn tell(&mut self, line: &str) {
        if self.failure.is_some() {
            return;
        }
        let to_stderr = self.lines_to_stderr;
        let written = self.bar.suspend(|| {
            use std::io::Write;
            if to_stderr {
                eprintln!("{line}");
                Ok(())
            } else {
                let mut out = std::io::stdout().lock();
                writeln!(out, "{line}").and_then(|()| out.flush())
            }
        });
        self.failure = written.err();
    }
}

impl Observer for ProgressObserver {
    fn on_episode(&mut self, r: &EpisodeRecord) {
        self.bar.set_position(r.episode as u64);
        self.bar.set_message(format!("{} rules", r.rules));
        self.say(&format!(
            "episode {:>4}: {:>5} steps  reward {:>9}  {:>4} rules  max |Δq| {:.3}{}",
            r.episode,
            r.steps,
            r.reward,
            r.rules,
            r.max_q_change,
            if r.terminated { self.terminal_mark } else { "" }
        ));
    }

    fn on_end(&mut self, s: &RunSummary) {
        self.bar.finish_and_clear();
        let greedy = s.evaluation.as_ref().map_or(String::new(), |e| match e.episodes {
            1 => format!(
                "; the greedy episode: reward {:.1}, {}",
                e.mean_reward,
                if e.successes == 1 { "succeeded" } else { "failed" }
            ),
            n => format!(
                "; greedy on {n} fresh seeds: reward {:.1} ± {:.1}, {} of {n} succeed",
                e.mean_reward, e.sd_reward, e.successes
            ),
        });
        self.tell(&format!(
            "{} after {} episode{} with {} rules; last episode {} steps, reward {} ({} steps in all){greedy}",
            if s.converged { "converged" } else { "did not converge" },
            s.episodes,
            if s.episodes == 1 { "" } else { "s" },
            s.rules,
            s.final_steps,
            s.final_reward,
            s.total_steps
        ));
    }
}
