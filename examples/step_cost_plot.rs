//! Draw the `step_cost` benchmark: the time of one learning step against the rule count,
//! from criterion's estimates, into `docs/images/step-cost.svg` (or the path given).
//!
//! `cargo bench --bench hfriq -- step_cost && cargo run --release --example step_cost_plot`

use hfriq::plot::{ScalingSeries, scaling_svg};
use std::path::Path;

/// The rule counts the benchmark measures (`benches/hfriq.rs`, `step_cost`).
const RULES: [usize; 4] = [100, 1_000, 10_000, 100_000];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "docs/images/step-cost.svg".into());
    let root = Path::new(&std::env::var("CARGO_TARGET_DIR").unwrap_or_else(|_| "target".into())).join("criterion");
    let mut points = Vec::new();
    for m in RULES {
        let path = root.join(format!("step_cost/{m}/new/estimates.json"));
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("{}: {e} (run `cargo bench --bench hfriq -- step_cost` first)", path.display()))?;
        let estimates: serde_json::Value = serde_json::from_str(&text)?;
        let nanos = estimates["median"]["point_estimate"]
            .as_f64()
            .ok_or_else(|| format!("{}: no median.point_estimate", path.display()))?;
        points.push((m as f64, nanos / 1e3));
        println!("{m:>7} rules: {:>9.2} µs a step, {:>5.1} ns a rule", nanos / 1e3, nanos / m as f64);
    }
    let notes = vec![
        "friq-dense on Gymnasium's Mountain car: the greedy action at a new state, then the TD update of the pair before.".to_string(),
        "Rules at random over the state-action space, held at their count; the median of criterion's samples.".to_string(),
    ];
    let series = [ScalingSeries { name: "one learning step", points: &points }];
    let svg = scaling_svg("The cost of a step as the rule base grows", &notes, "rules", "µs a step", &series)?;
    let tmp = format!("{out}.tmp");
    std::fs::write(&tmp, svg)?;
    std::fs::rename(&tmp, &out)?;
    println!("wrote {out}");
    Ok(())
}
