//! The presets an environment hfriq does not ship gets (`friq` and `friq-dense` of
//! `hfriq::registry::generic*`), measured on the four Gymnasium tasks given as unknown
//! environments: the bounds a Python user gives (Gymnasium's where finite, else the task's
//! `friq` universes), each task's own stop test, seeds 31–40. Prints, per task and preset,
//! the runs that converge, their median environment steps and rules, and greedy successes.
//!
//! `cargo run --release --example generic_presets [FIRST_SEED] [RUNS] [KEY=JSON …]`: each
//! `KEY=JSON` sets a parameter of `friq-dense`, as `hfriq train --set` does; `TASKS=gym-a,gym-b`
//! in the environment runs those tasks alone, and `DENSE_ONLY=1` leaves out `friq`.

use hfriq::learn::RunBuilder;
use hfriq::registry::{entry, generic, generic_dense, preset};
use hfriq::stats::quantile;
use rayon::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let first: u64 = args.next().map_or(Ok(31), |a| a.parse())?;
    let runs: u64 = args.next().map_or(Ok(10), |a| a.parse())?;
    let settings = args.map(|a| hfriq::learn::parse_setting(&a)).collect::<Result<Vec<_>, _>>()?;
    println!("| task | preset | converged | median steps | median rules | greedy successes |");
    println!("|---|---|---|---|---|---|");
    let only = std::env::var("TASKS").unwrap_or_default();
    let tasks = ["gym-mountain-car", "gym-cart-pole", "gym-pendulum", "gym-acrobot"];
    for task in tasks.into_iter().filter(|t| only.is_empty() || only.split(',').any(|o| o == *t)) {
        let known = (entry(task)?.make)();
        let mut spec = known.spec().clone();
        let friq = preset("friq", &spec)?;
        for (o, u) in spec.observation.iter_mut().zip(&friq.interpolation.universes) {
            if !(o.lo.is_finite() && o.hi.is_finite()) {
                (o.lo, o.hi) = (u.lo, u.hi);
            }
        }
        let stop = preset(hfriq::registry::default_preset(&spec, false), &spec)?.convergence;
        spec.name = format!("unknown-{task}");
        let presets = [("friq", generic as fn(&_) -> _), ("friq-dense", generic_dense)];
        let skip_friq = std::env::var_os("DENSE_ONLY").is_some();
        for (name, make) in presets.into_iter().filter(|(n, _)| !(skip_friq && *n == "friq")) {
            let mut params = make(&spec)?;
            if name == "friq-dense" {
                params = params.with_settings(&settings)?;
            }
            params.convergence = stop.clone();
            let results: Vec<_> = (first..first + runs)
                .into_par_iter()
                .map(|seed| {
                    let mut env = (entry(task).map_err(|e| e.to_string())?.make)();
                    let mut trainer =
                        RunBuilder::new(params.clone(), &spec).seed(seed).build().map_err(|e| e.to_string())?;
                    trainer.run(env.as_mut(), &mut []).map_err(|e| e.to_string())
                })
                .collect::<Result<_, String>>()?;
            let converged: Vec<_> = results.iter().filter(|r| r.converged).collect();
            let median = |f: &dyn Fn(&hfriq::run::RunSummary) -> f64| {
                let mut v: Vec<f64> = converged.iter().map(|r| f(r)).collect();
                v.sort_by(f64::total_cmp);
                if v.is_empty() { "—".to_string() } else { format!("{:.0}", quantile(&v, 0.5)) }
            };
            let greedy: usize = results.iter().filter_map(|r| r.evaluation.as_ref()).map(|e| e.successes).sum();
            let evaluated: usize = results.iter().filter_map(|r| r.evaluation.as_ref()).map(|e| e.episodes).sum();
            println!(
                "| {task} | {name} | {} of {runs} | {} | {} | {greedy} of {evaluated} |",
                converged.len(),
                median(&|r| r.total_steps as f64),
                median(&|r| r.rules as f64),
            );
        }
    }
    Ok(())
}
