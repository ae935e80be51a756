//! The reference FRIQ-learning framework's Mountain car run, episode for episode (docs/design.md §3.5;
//! the paper's Table 1 row I).

use hfriq::env::{Environment, MountainCar};
use hfriq::learn::RunBuilder;
use hfriq::registry::preset;
use hfriq::run::{EpisodeRecord, Observer, RunSummary};

#[derive(Default)]
struct Log(Vec<EpisodeRecord>);

impl Observer for Log {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.0.push(record.clone());
    }
    fn on_end(&mut self, _: &RunSummary) {}
}

fn run(name: &str, adjust: impl FnOnce(&mut hfriq::learn::FriqParams)) -> (RunSummary, Vec<EpisodeRecord>) {
    let mut env = MountainCar::new();
    let mut params = preset(name, env.spec()).unwrap();
    adjust(&mut params);
    let mut trainer = RunBuilder::new(params, env.spec()).build().unwrap();
    let mut log = Log::default();
    let summary = trainer.run(&mut env, &mut [&mut log]).unwrap();
    (summary, log.0)
}

#[test]
fn reference_run_matches_episode_for_episode() {
    let (summary, log) = run("friq-reference", |_| {});
    let rules: Vec<usize> = log.iter().take(12).map(|r| r.rules).collect();
    let steps: Vec<usize> = log.iter().take(12).map(|r| r.steps).collect();
    assert_eq!(rules, [20, 29, 29, 42, 69, 84, 88, 89, 91, 93, 95, 100]);
    assert_eq!(steps, [1000, 1000, 1000, 1000, 1000, 664, 779, 291, 437, 1000, 993, 608]);
    assert_eq!(log[0].reward, -10000.0);
    assert!(summary.converged);
    assert_eq!(summary.episodes, 29);
    assert_eq!(summary.rules, 110);
    assert_eq!(summary.final_steps, 472);
    assert_eq!(summary.final_reward, -3710.0);
    let last_two = &log[log.len() - 2..];
    assert!(last_two.iter().all(|r| r.steps == 472 && r.reward == -3710.0 && r.reached_goal));
}

#[test]
fn without_the_quirk_the_run_converges_earlier() {
    let (summary, _) = run("friq-reference-plain", |_| {});
    assert!(summary.converged);
    assert_eq!((summary.episodes, summary.rules), (20, 93));
}

#[test]
fn with_the_quirk_gamma_099_and_2000_steps_give_the_same_as_without() {
    let (summary, _) = run("friq-reference", |p| {
        p.update.gamma = 0.99;
        p.episode.max_steps = 2000;
    });
    assert_eq!((summary.episodes, summary.rules), (20, 93));
}
