//! The figures, made as a user makes them (`hfriq plot …`, `train --out`, `report`,
//! `experiment`), read back as XML: each has its title, axis labels with units, legend
//! entries, integer ticks printed as integers, and no two texts that overprint; bad input is a
//! located error.

use crate::common::hfriq;
use hfriq::rules::{RuleKind, load_rule_base};
use std::path::{Path, PathBuf};

fn ok(args: &[&str]) {
    let o = hfriq(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

/// A failure with exit code 2, no panic, and the message naming what was wrong.
fn bad_input(args: &[&str], must_contain: &[&str]) {
    let o = hfriq(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for s in must_contain {
        assert!(err.contains(s), "'{s}' not in: {err}");
    }
}

/// One `<text>` of an SVG.
#[derive(Debug, Clone)]
struct Label {
    text: String,
    x: f64,
    y: f64,
    size: f64,
    anchor: String,
    rotated: bool,
    bold: bool,
}

/// A rectangle of an SVG: its box and fill.
#[derive(Debug, Clone)]
struct Box {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
    fill: String,
}

/// An SVG figure, parsed.
struct Figure {
    labels: Vec<Label>,
    boxes: Vec<Box>,
    path: PathBuf,
}

fn read(path: &Path) -> Figure {
    let source = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&source).unwrap_or_else(|e| panic!("{}: not XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let number = |n: &roxmltree::Node, a: &str| n.attribute(a).unwrap_or("0").parse::<f64>().unwrap();
    let mut labels = Vec::new();
    let mut boxes = Vec::new();
    for n in doc.descendants() {
        match n.tag_name().name() {
            "text" => labels.push(Label {
                text: n.text().unwrap_or_default().trim().to_string(),
                x: number(&n, "x"),
                y: number(&n, "y"),
                size: number(&n, "font-size"),
                anchor: n.attribute("text-anchor").unwrap_or("start").to_string(),
                rotated: n.attribute("transform").is_some(),
                bold: n.attribute("font-weight") == Some("bold"),
            }),
            "rect" if n.attribute("fill").is_some_and(|f| f != "none") => boxes.push(Box {
                x: number(&n, "x"),
                y: number(&n, "y"),
                w: number(&n, "width"),
                h: number(&n, "height"),
                fill: n.attribute("fill").unwrap_or_default().to_string(),
            }),
            _ => {}
        }
    }
    Figure { labels, boxes, path: path.into() }
}

/// How wide a character is, in ems (a sans-serif's widths, rounded up; bold is 15 % wider).
fn em(c: char) -> f64 {
    match c {
        'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | 'I' | '·' => 0.34,
        ' ' | '(' | ')' | '[' | ']' | 'f' | 't' | 'r' | '-' | '/' => 0.42,
        'm' | 'w' | 'M' | 'W' | '%' | '@' | '—' | '×' | '→' | '≤' | '≥' => 1.0,
        'A'..='Z' | '#' | '&' | '±' => 0.76,
        _ => 0.64,
    }
}

impl Label {
    /// The box the text covers (x0, y0, x1, y1), vertically centred on y as the figures draw
    /// it, turned a quarter for a rotated text.
    fn area(&self) -> (f64, f64, f64, f64) {
        let w = self.text.chars().map(em).sum::<f64>() * self.size * if self.bold { 1.15 } else { 1.0 };
        let h = 1.2 * self.size;
        if self.rotated {
            return (self.x - h / 2.0, self.y - w / 2.0, self.x + h / 2.0, self.y + w / 2.0);
        }
        let x0 = match self.anchor.as_str() {
            "middle" => self.x - w / 2.0,
            "end" => self.x - w,
            _ => self.x,
        };
        (x0, self.y - h / 2.0, x0 + w, self.y + h / 2.0)
    }
}

impl Figure {
    fn texts(&self) -> Vec<&str> {
        self.labels.iter().map(|l| l.text.as_str()).collect()
    }

    fn has(&self, text: &str) -> bool {
        self.labels.iter().any(|l| l.text == text)
    }

    /// The texts are there, each as one whole label.
    fn assert_has(&self, texts: &[&str]) {
        for t in texts {
            assert!(self.has(t), "{}: no label '{t}' among {:?}", self.path.display(), self.texts());
        }
    }

    /// A label that starts with `prefix`.
    fn starting(&self, prefix: &str) -> &Label {
        self.labels
            .iter()
            .find(|l| l.text.starts_with(prefix))
            .unwrap_or_else(|| panic!("{}: no label starting '{prefix}' among {:?}", self.path.display(), self.texts()))
    }

    /// The title is the first text.
    fn assert_title(&self, prefix: &str) {
        assert!(self.labels[0].text.starts_with(prefix), "{}: title {:?}", self.path.display(), self.labels[0].text);
    }

    /// No two texts share any area.
    fn assert_no_overprint(&self) {
        for (i, a) in self.labels.iter().enumerate() {
            let p = a.area();
            for b in &self.labels[i + 1..] {
                let q = b.area();
                let overlap = p.0 < q.2 - 0.5 && q.0 < p.2 - 0.5 && p.1 < q.3 - 0.5 && q.1 < p.3 - 0.5;
                assert!(!overlap, "{}: '{}' overprints '{}'", self.path.display(), a.text, b.text);
            }
        }
    }

    /// Every label that is a number is an integer, printed without a decimal point.
    fn assert_integer_ticks(&self) {
        for l in &self.labels {
            if l.text.parse::<f64>().is_ok() {
                assert!(!l.text.contains('.'), "{}: tick '{}' of integer values", self.path.display(), l.text);
            }
        }
    }

    /// The fill of the legend swatch beside the legend text `text`.
    fn swatch_of(&self, text: &str) -> String {
        let l = self.labels.iter().find(|l| l.text == text).unwrap_or_else(|| panic!("no legend entry '{text}'"));
        self.boxes
            .iter()
            .filter(|b| b.x + b.w <= l.x && b.x + b.w > l.x - 12.0 && b.y <= l.y && b.y + b.h >= l.y)
            .map(|b| b.fill.clone())
            .next()
            .unwrap_or_else(|| panic!("no swatch beside '{text}'"))
    }
}

/// `hfriq train` (case I, the default) into the run folder `case-one` in `dir`, its log
/// beside it as `case-one.jsonl`.
fn case_one(dir: &Path) -> PathBuf {
    let run = dir.join("case-one");
    let log = dir.join("case-one.jsonl");
    ok(&["train", "-q", "--out", run.to_str().unwrap(), "--jsonl", log.to_str().unwrap()]);
    run
}

fn count(base: &hfriq::rules::RuleBase, kind: RuleKind) -> usize {
    (0..base.len()).filter(|&i| base.kind(i) == kind).count()
}

#[test]
fn train_out_writes_the_runs_curves_and_its_policy_map() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = case_one(tmp.path());
    let base = load_rule_base(&dir.join("rules.json")).unwrap();
    let curves = read(&dir.join("curves.svg"));
    curves.assert_title("Training run (mountain-car)");
    curves.assert_has(&["steps", "total reward", "rules", "episode", "per episode"]);
    curves.assert_has(&["episode ended in a terminal state", "episode cut at the step limit"]);
    assert!(curves.starting("converged after 29 episodes with 110 rules").text.contains("472 steps"));
    curves.assert_integer_ticks();
    curves.assert_no_overprint();
    // One episode axis: labelled once, under the last panel.
    assert_eq!(curves.labels.iter().filter(|l| l.text == "episode").count(), 1);

    let policy = read(&dir.join("policy.svg"));
    policy.assert_title(&format!("Greedy policy after 29 episodes ({} rules, mountain-car)", base.len()));
    policy.assert_has(&["position (m)", "velocity (m/step)", "greedy force", "LEFT (-1)", "STOPPED (0)", "RIGHT (1)"]);
    policy.assert_has(&[
        &format!("corner rules ({})", count(&base, RuleKind::Corner)),
        &format!("learned rules ({})", count(&base, RuleKind::Learned)),
    ]);
    assert!(!policy.texts().iter().any(|t| t.starts_with("expert rule")), "case I has no expert rules");
    policy.assert_no_overprint();
    // The map is drawn in the legend's colours: each action's region is there, three of them.
    let fills: Vec<String> = ["LEFT (-1)", "STOPPED (0)", "RIGHT (1)"].iter().map(|a| policy.swatch_of(a)).collect();
    assert!(fills[0] != fills[1] && fills[1] != fills[2] && fills[0] != fills[2], "{fills:?}");
    for f in &fills {
        let area: f64 = policy.boxes.iter().filter(|b| &b.fill == f).map(|b| b.w * b.h).sum();
        assert!(area > 2000.0, "{f}: {area} px² of the map");
    }
}

/// Pendulum observes its angle as cos and sin: its run folder's map is drawn over the angle
/// and the velocity, and its curves show the moving average and the stop test's line.
#[test]
fn a_pendulum_run_is_drawn_over_its_angle_with_the_stop_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    ok(&["train", "--env", "gym-pendulum", "--max-episodes", "25", "-q", "--out", out.to_str().unwrap()]);
    let policy = read(&out.join("policy.svg"));
    policy.assert_has(&["theta (rad, from its cos and sin)", "velocity (rad/s)"]);
    // The angle and the velocity are the whole state: nothing is fixed, no cos or sin shown.
    assert!(!policy.texts().iter().any(|t| t.contains("fixed at") || t.contains("cos_theta")), "{:?}", policy.texts());
    policy.assert_no_overprint();
    let curves = read(&out.join("curves.svg"));
    curves.assert_has(&["reward, mean of the last 20 episodes", "stop test: that mean above -250"]);
    curves.assert_no_overprint();
}

#[test]
fn the_policy_map_shows_the_greedy_action_where_it_is() {
    use hfriq::env::{Environment, MountainCar};
    use hfriq::learn::QFunction;
    use hfriq::plot::{Plane, policy_map_svg};
    let env = MountainCar::new();
    let config = hfriq::registry::preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
    let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
    // LEFT is worth most on the left of the valley, RIGHT on the right.
    q.push(RuleKind::Learned, &[-1.4, 0.0, -1.0], 100.0, None).unwrap();
    q.push(RuleKind::Learned, &[0.4, 0.0, 1.0], 100.0, None).unwrap();
    let plane = Plane::new(q.base().dimensions(), None, None, &[]).unwrap().with_cells(50, 45);
    let corners = count(q.base(), RuleKind::Corner);
    let svg = policy_map_svg(&mut q, &env.spec().actions, &plane, "mountain-car", "two rules").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("two.svg");
    std::fs::write(&path, svg).unwrap();
    let figure = read(&path);
    let (left, right) = (figure.swatch_of("LEFT (-1)"), figure.swatch_of("RIGHT (1)"));
    // The map lies left of the legend.
    let map: Vec<&Box> =
        figure.boxes.iter().filter(|b| (b.fill == left || b.fill == right) && b.x + b.w < 630.0).collect();
    let leftmost = map.iter().min_by(|a, b| a.x.total_cmp(&b.x)).unwrap();
    let rightmost = map.iter().max_by(|a, b| (a.x + a.w).total_cmp(&(b.x + b.w))).unwrap();
    assert_eq!((&leftmost.fill, &rightmost.fill), (&left, &right));
    figure.assert_has(&["learned rules (2)", &format!("corner rules ({corners})")]);
}

#[test]
fn plot_policy_and_value_of_a_saved_rule_base() {
    let dir = tempfile::tempdir().unwrap();
    let rules = case_one(dir.path()).join("rules.json");
    let (policy, value) = (dir.path().join("policy.svg"), dir.path().join("value.svg"));
    ok(&["plot", "policy", rules.to_str().unwrap(), "--x", "velocity", "--out", policy.to_str().unwrap()]);
    let p = read(&policy);
    p.assert_title("Greedy policy of rules.json (110 rules, mountain-car)");
    // Axes swapped as asked: velocity along x, position along y.
    let (x_label, y_label) = (p.starting("velocity (m/step)"), p.starting("position (m)"));
    assert!(!x_label.rotated && y_label.rotated);
    p.assert_no_overprint();
    ok(&["plot", "value", rules.to_str().unwrap(), "--resolution", "60", "--out", value.to_str().unwrap()]);
    let v = read(&value);
    v.assert_title("Value of rules.json");
    v.assert_has(&["max over force of Q (return)", "position (m)", "velocity (m/step)", "rules"]);
    assert!(v.starting("60 × 54 grid of states").text.contains("110 rules"));
    // The colour bar: 20 bands, and its ticks are numbers.
    let ticks = v.labels.iter().filter(|l| l.x > 652.0 && l.text.parse::<f64>().is_ok()).count();
    assert!(ticks >= 3, "colour-bar ticks: {:?}", v.texts());
    v.assert_no_overprint();
}

#[test]
fn plot_run_reads_a_train_log_and_says_when_it_has_no_summary() {
    let dir = tempfile::tempdir().unwrap();
    let log = case_one(dir.path()).with_extension("jsonl");
    let out = dir.path().join("run.svg");
    ok(&["plot", "run", log.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let f = read(&out);
    f.assert_title("Training run: case-one.jsonl");
    f.assert_has(&["steps", "total reward", "rules", "episode"]);
    f.assert_integer_ticks();
    f.assert_no_overprint();
    // A log cut before its summary (an interrupted run) is drawn and said to be one.
    let text = std::fs::read_to_string(&log).unwrap();
    let cut = dir.path().join("cut.jsonl");
    std::fs::write(&cut, text.lines().take(10).collect::<Vec<_>>().join("\n")).unwrap();
    ok(&["plot", "run", cut.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    read(&out).starting("no summary line: the log ends after episode 10");
    // A line that is not an episode is named.
    std::fs::write(&cut, format!("{}\n{{\"episode\": 2}}\n", text.lines().next().unwrap())).unwrap();
    bad_input(&["plot", "run", cut.to_str().unwrap(), "--out", out.to_str().unwrap()], &["cut.jsonl:2:"]);
    bad_input(&["plot", "run", "no/such.jsonl", "--out", out.to_str().unwrap()], &["no/such.jsonl"]);
    assert!(!dir.path().join("no").exists());
    // A run folder stands for its episodes.jsonl; its rule base is named as one.
    let folder = dir.path().join("case-one");
    ok(&["plot", "run", folder.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    read(&out).assert_title("Training run: case-one");
    let rules = folder.join("rules.json");
    bad_input(
        &["plot", "run", rules.to_str().unwrap(), "--out", out.to_str().unwrap()],
        &["is a rule base, not a run's log"],
    );
}

#[test]
fn an_experiments_curves_have_a_panel_per_case_and_say_how_stopped_runs_count() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t1");
    ok(&["experiment", "table1", "--seeds", "2", "--jobs", "1", "--out", out.to_str().unwrap()]);
    let f = read(&out.join("learning_curves.svg"));
    f.assert_title("Learning curves of Table 1");
    f.assert_has(&["I", "II.0", "II.a", "II.b", "II.c", "II.d", "III.a", "III.b", "III.c", "III.d"]);
    f.assert_has(&["median of the runs", "inter-quartile range (25–75 %)", "the paper's episodes"]);
    f.assert_has(&["where a converged run stopped (one tick a run)", "episode", "steps per episode"]);
    f.starting("Steps per episode over each case's runs. A run that has stopped counts at its last episode's steps");
    f.starting("Episodes up to ");
    assert!(f.has("2 runs; paper 29"), "{:?}", f.texts());
    f.assert_integer_ticks();
    f.assert_no_overprint();
    // The rows are the groups: I with the control II.0, then II.a–d, then III.a–d, each row
    // at one height.
    let y = |case: &str| f.labels.iter().find(|l| l.text == case).unwrap().y;
    assert!(y("I") == y("II.0") && y("I") < y("II.a") && y("II.a") == y("II.d"));
    assert!(y("II.d") < y("III.a") && y("III.a") == y("III.d"));
    // `hfriq plot experiment` draws the same figure from the folder.
    let again = dir.path().join("again.svg");
    ok(&["plot", "experiment", out.to_str().unwrap(), "--out", again.to_str().unwrap()]);
    assert_eq!(std::fs::read(&again).unwrap(), std::fs::read(out.join("learning_curves.svg")).unwrap());
    bad_input(&["plot", "experiment", dir.path().to_str().unwrap(), "--out", again.to_str().unwrap()], &["runs.jsonl"]);
}

#[test]
fn the_validation_plot_has_a_legend_the_fates_and_units() {
    let dir = tempfile::tempdir().unwrap();
    let (run, report) = (dir.path().join("run.json"), dir.path().join("report.md"));
    ok(&[
        "train",
        "-q",
        "--expert",
        "experts/mountain_car/random.rules",
        "--optimize",
        "--save",
        run.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let f = read(&report.with_extension("svg"));
    f.assert_title("Expert validation report: experts/mountain_car/random.rules");
    f.assert_has(&["injected force", "LEFT (-1)", "STOPPED (0)", "RIGHT (1)", "fate"]);
    f.assert_has(&["where it was injected", "confirmed", "unverified (on its own word)", "corrected"]);
    f.assert_has(&["merged (where it was merged)"]);
    f.assert_has(&["position (m)", "velocity (m/step)", "R#", "largest move"]);
    f.starting("merged into R#1 (id ");
    f.starting("position × velocity, the dimensions in which the rules moved most; 3 of 17 expert rules confirmed");
    // Every one of the 17 rules has its row in the table, and a label on the plot.
    let table_x = f.labels.iter().find(|l| l.text == "R#").unwrap().x;
    let mut rows: Vec<usize> = f.labels.iter().filter(|l| l.x == table_x).filter_map(|l| l.text.parse().ok()).collect();
    rows.sort_unstable();
    assert_eq!(rows, (1..=17).collect::<Vec<usize>>());
    let labelled: Vec<usize> = f
        .labels
        .iter()
        .filter_map(|l| l.text.strip_prefix("R#"))
        .flat_map(|t| t.split(", ").filter_map(|n| n.parse().ok()).collect::<Vec<usize>>())
        .collect();
    assert_eq!(labelled.len(), 17, "{labelled:?}");
    f.assert_no_overprint();
    let table = std::fs::read_to_string(&report).unwrap();
    assert!(table.contains("| moved (vague distance, scaled units) | largest move (% of its range) |"), "{table}");

    // The axes as asked.
    let out = dir.path().join("v.svg");
    ok(&[
        "plot",
        "validation",
        run.to_str().unwrap(),
        "--x",
        "velocity",
        "--y",
        "position",
        "--out",
        out.to_str().unwrap(),
    ]);
    let v = read(&out);
    v.starting("velocity × position, the dimensions in which the rules moved most");
    assert!(!v.starting("velocity (m/step)").rotated && v.starting("position (m)").rotated);
    v.assert_no_overprint();
    // A base without expert rules has nothing to validate.
    let plain = case_one(dir.path()).join("rules.json");
    bad_input(
        &["plot", "validation", plain.to_str().unwrap(), "--out", out.to_str().unwrap()],
        &["rules.json", "no injected expert rules"],
    );
}

#[test]
fn the_validation_plot_of_pendulum_is_in_the_dimension_its_rules_moved_in() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("pendulum.md");
    ok(&[
        "train",
        "-q",
        "--env",
        "gym-pendulum",
        "--preset",
        "friq",
        "--expert",
        "experts/gym/pendulum.rules",
        "--optimize",
        "--max-episodes",
        "12",
        "--report",
        report.to_str().unwrap(),
    ]);
    let f = read(&report.with_extension("svg"));
    // The expert rules were tuned in velocity only: it is on the plot, with its unit.
    let table = std::fs::read_to_string(&report).unwrap();
    assert!(table.contains("(velocity) |"), "{table}");
    assert!(f.starting("velocity × ").text.contains("the dimensions in which the rules moved most"));
    f.assert_has(&["velocity (rad/s)", "injected torque", "LEFT (-2)", "RIGHT (2)"]);
    f.assert_no_overprint();
}

#[test]
fn bad_plot_input_is_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let rules = case_one(dir.path()).join("rules.json");
    let rules = rules.to_str().unwrap();
    let out = dir.path().join("x.svg");
    let out = out.to_str().unwrap();
    bad_input(
        &["plot", "policy", rules, "--x", "speed", "--out", out],
        &["rules.json", "unknown dimension 'speed'", "position, velocity"],
    );
    bad_input(&["plot", "value", rules, "--y", "force", "--out", out], &["'force' is the action dimension"]);
    bad_input(&["plot", "policy", rules, "--x", "velocity", "--y", "velocity", "--out", out], &["both axes"]);
    bad_input(&["plot", "policy", rules, "--at", "velocity=0", "--out", out], &["'velocity' is an axis"]);
    bad_input(&["plot", "policy", rules, "--at", "velocity", "--out", out], &["--at", "NAME=VALUE"]);
    bad_input(&["plot", "policy", rules, "--resolution", "5", "--out", out], &["--resolution"]);
    bad_input(&["plot", "policy", "no/such.json", "--out", out], &["no/such.json"]);
    // A Mountain car base read as cart-pole's: the dimensions do not match.
    bad_input(&["plot", "policy", rules, "--env", "gym-cart-pole", "--out", out], &["rules.json"]);
    let not_json = dir.path().join("bad.json");
    std::fs::write(&not_json, "{\"format\": ").unwrap();
    bad_input(&["plot", "policy", not_json.to_str().unwrap(), "--out", out], &["bad.json"]);
    assert!(!Path::new(out).exists(), "nothing is written for bad input");
}

#[test]
fn a_comparisons_curves_draw_its_learners_over_one_another_per_task() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("compare");
    ok(&["experiment", "compare", "--seeds", "2", "--env", "gym-pendulum", "--out", out.to_str().unwrap()]);
    let f = read(&out.join("comparison_curves.svg"));
    f.assert_title("Learning curves of FRIQ, HFRIQ and tile-coding Sarsa(λ) on the Gymnasium tasks");
    f.assert_has(&["friq", "friq-dense", "hfriq", "tile-sarsa", "gym-pendulum", "environment steps"]);
    f.assert_has(&["inter-quartile range (25–75 %)", "the stop test's minimum", "where a converged run stopped"]);
    f.assert_has(&["stop test: mean of 20 episodes above -250", "mean reward of the last 20 episodes"]);
    f.starting("Each learner's median over its runs of the stop test's mean reward");
    f.assert_integer_ticks();
    f.assert_no_overprint();
    // `hfriq plot comparison` draws the same figure from the folder, and only from a comparison.
    let again = dir.path().join("again.svg");
    ok(&["plot", "comparison", out.to_str().unwrap(), "--out", again.to_str().unwrap()]);
    assert_eq!(std::fs::read(&again).unwrap(), std::fs::read(out.join("comparison_curves.svg")).unwrap());
    let t1 = dir.path().join("t1");
    ok(&["experiment", "table1", "--seeds", "1", "--jobs", "1", "--out", t1.to_str().unwrap()]);
    bad_input(&["plot", "comparison", t1.to_str().unwrap(), "--out", again.to_str().unwrap()], &["not a comparison"]);
}
