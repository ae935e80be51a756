use super::setup::{Setup, load_experts, load_with_rule_base};
use super::{CliError, write_file};
use clap::{Args, Subcommand};
use hfriq::knowledge::{fragment, partial, random_base};
use hfriq::learn::QFunction;
use hfriq::reduce::{DistillBy, default_min_margin, distill, distill_at, lattice_states};
use hfriq::registry;
use hfriq::rules::render_expert_rules;
use hfriq::seeds::stream;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct DistillArgs {
    /// A (reduced) rule base.
    input: PathBuf,
    /// The expert rule file to write.
    #[arg(long, value_name = "FILE.rules")]
    out: PathBuf,
    /// Let corner rules' states take part.
    #[arg(long)]
    include_corners: bool,
    /// How a state's action is chosen: the interpolated greedy action, or the best rule's.
    #[arg(long, value_enum, default_value = "greedy")]
    by: ByArg,
    /// With `--by greedy`, leave out a state where the greedy action leads the next best by
    /// less than this (default: a hundredth of the range of the base's consequents); 0 keeps
    /// every state.
    #[arg(long, value_name = "Q")]
    min_margin: Option<f64>,
    /// Distil at the states of a lattice K times finer than the rules' (each gap between
    /// neighbouring rule coordinates cut into K); with `--by greedy` only. Default: 2 where
    /// the base was learned on observations as they come and its preset's experts advise
    /// (`friq-dense` on cart-pole, Pendulum and Acrobot): the greedy action changes between
    /// rule states, and advice speaks only in the greedy choice. Otherwise the rules' own
    /// states: on quantised observations they are the only states the learner saw, and taught
    /// experts give every state they are taught at the same margin (1 is that lattice).
    #[arg(long, value_name = "K")]
    refine: Option<usize>,
    #[command(flatten)]
    setup: Setup,
}

/// `--refine` for a base learned on observations as they come, whose experts advise.
const DEFAULT_REFINE: usize = 2;

/// The most states `--refine` may ask for.
const MAX_LATTICE_STATES: usize = 200_000;

/// `--by`: the library's [`DistillBy`] as a command-line value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ByArg {
    /// The greedy action of the interpolated Q-function at the state.
    Greedy,
    /// The action of the rule with the largest q at exactly that state.
    RuleQ,
}

impl From<ByArg> for DistillBy {
    fn from(b: ByArg) -> Self {
        match b {
            ByArg::Greedy => DistillBy::Greedy,
            ByArg::RuleQ => DistillBy::RuleQ,
        }
    }
}

pub fn distill_run(args: DistillArgs) -> Result<(), CliError> {
    super::check_output(&args.out)?;
    super::check_not_input(&args.out, &args.input)?;
    let (environment, params, base) = load_with_rule_base(&args.input, &args.setup)?;
    let spec = environment.spec();
    let config = params.check_for(spec)?;
    let mut q = QFunction::new(base.clone(), config.five().clone())
        .map_err(|e| CliError::Input(format!("{}: {e}", args.input.display())))?;
    let margin = match args.min_margin {
        Some(m) if !(m.is_finite() && m >= 0.0) => {
            return Err(CliError::Input(format!("--min-margin {m}: must be a non-negative number")));
        }
        Some(m) => m,
        None => default_min_margin(&base),
    };
    let shown_margin = if margin >= 1e6 { format!("{margin:.4e}") } else { format!("{margin:.4}") };

    // On continuous observations the policy lives between the rules' states too, and advice
    // can follow it there (docs/results.md, *The distill workflow*).
    let p = config.params();
    let advised = p.injection.placement == hfriq::knowledge::ExpertPlacement::Advised;
    let refine = args.refine.or_else(|| {
        (args.by == ByArg::Greedy && !p.episode.quantise_observations && advised).then_some(DEFAULT_REFINE)
    });
    let experts = match (refine, args.by) {
        (None, by) => distill(&mut q, &spec.actions, by.into(), args.include_corners, margin),
        (Some(_), ByArg::RuleQ) => {
            return Err(CliError::Input("--refine: needs --by greedy (a lattice state has no rule of its own)".into()));
        }
        (Some(k), ByArg::Greedy) => {
            let states = lattice_states(&base, k, args.include_corners, MAX_LATTICE_STATES)
                .map_err(|e| CliError::Input(format!("--refine {k}: {e}")))?;
            distill_at(&mut q, &states, &spec.actions, margin)
        }
    }
    .map_err(|e| CliError::Input(e.to_string()))?;
    let states = match refine {
        Some(k) => format!("each state of a lattice {k} times finer than its rules'"),
        None => "each state of its rules".to_string(),
    };
    let how = match args.by.into() {
        DistillBy::Greedy if margin > 0.0 => format!(
            "the greedy action of the interpolated Q-function,\nwhere it leads the next best by at least {shown_margin}"
        ),
        DistillBy::Greedy => "the greedy action of the interpolated Q-function".to_string(),
        DistillBy::RuleQ => "the action of the rule with the largest q".to_string(),
    };
    let header = format!(
        "Distilled from {} ({} rules) by `hfriq distill`:\nfor {states}, {how}.",
        args.input.display(),
        base.len()
    );
    if experts.rules.is_empty() {
        // A rule file holds at least one rule (the reader refuses an empty one).
        return Err(CliError::Run(format!(
            "{}: no state gives an expert rule (the greedy action leads by {shown_margin} nowhere); nothing written",
            args.input.display()
        )));
    }
    write_file(&args.out, render_expert_rules(&experts, base.dimensions(), &header).as_bytes())?;
    outln!("{} expert rules from {} rules", experts.rules.len(), base.len());
    Ok(())
}

#[derive(Debug, Args)]
pub struct ExpertsArgs {
    #[command(subcommand)]
    kind: ExpertsKind,
}

#[derive(Debug, Subcommand)]
enum ExpertsKind {
    /// COUNT rules of the base, drawn without replacement (case b).
    Fragment(DrawArgs),
    /// The base with COUNT actions changed (case c).
    Partial(DrawArgs),
    /// COUNT rules with random states (grid terms) and actions (case d).
    Random(DrawArgs),
    /// Judge each rule of a Mountain car base against the task's own solution: the fewest steps
    /// to the goal from the rule's state with its action held in its grid cell, against the
    /// other actions (value iteration on a fine grid, exact rollouts); exit 1 if any is wrong.
    Check(CheckArgs),
}

#[derive(Debug, Args)]
struct CheckArgs {
    /// The expert rules to judge.
    rules: PathBuf,
    /// Steps more than the best action's that an action may take and still be correct.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE, value_parser = super::whole_number)]
    tolerance: usize,
    /// Write the base with each wrong rule's action replaced by the best action at its state.
    #[arg(long, value_name = "FILE.rules", conflicts_with = "keep")]
    fix: Option<PathBuf>,
    /// Write the base's correct rules alone.
    #[arg(long, value_name = "FILE.rules")]
    keep: Option<PathBuf>,
    #[command(flatten)]
    setup: Setup,
}

#[derive(Debug, Args)]
struct DrawArgs {
    /// The base to draw from (for `random`: gives the default count).
    #[arg(long, value_name = "FILE.rules")]
    from: PathBuf,
    /// Seed of the draw.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
    seed: u64,
    /// How many rules to draw or change (defaults: fragment 10, partial 6, random the size of --from).
    #[arg(long)]
    count: Option<usize>,
    /// The expert rule file to write.
    #[arg(long, value_name = "FILE.rules")]
    out: PathBuf,
    #[command(flatten)]
    setup: Setup,
}

pub fn experts_run(args: ExpertsArgs) -> Result<(), CliError> {
    let (name, draw) = match &args.kind {
        ExpertsKind::Fragment(d) => ("fragment", d),
        ExpertsKind::Partial(d) => ("partial", d),
        ExpertsKind::Random(d) => ("random", d),
        ExpertsKind::Check(c) => return check_run(c),
    };
    if let Some(count) = draw.count.filter(|&c| c > hfriq::knowledge::MAX_DRAWN_RULES) {
        return Err(CliError::Input(format!(
            "--count {count}: at most {} rules a draw",
            hfriq::knowledge::MAX_DRAWN_RULES
        )));
    }
    super::check_not_input(&draw.out, &draw.from)?;
    let (environment, params) = draw.setup.load()?;
    if draw.count == Some(0) {
        return Err(CliError::Input("--count 0: a rule file holds at least one rule".into()));
    }
    let params = draw.setup.settled(params, environment.as_ref())?;
    let from = load_experts(&draw.from, &params, environment.as_ref())?;
    let actions = &environment.spec().actions;
    let drawn_from = matches!(args.kind, ExpertsKind::Fragment(_) | ExpertsKind::Partial(_));
    if let Some(count) = draw.count.filter(|&c| drawn_from && c > from.rules.len()) {
        return Err(CliError::Input(format!(
            "--count {count}: {} holds {} rules",
            draw.from.display(),
            from.rules.len()
        )));
    }
    let mut rng = stream(draw.seed, &format!("experts-{name}"));
    let drawn = match &args.kind {
        ExpertsKind::Fragment(_) => fragment(&from, draw.count.unwrap_or(10), &mut rng),
        ExpertsKind::Partial(_) => partial(&from, draw.count.unwrap_or(6), actions, &mut rng),
        ExpertsKind::Check(_) => unreachable!("judged above"),
        ExpertsKind::Random(_) => {
            random_base(draw.count.unwrap_or(from.rules.len()), &params.rules.dimensions, actions, &mut rng)
        }
    };
    let header = format!(
        "hfriq experts {name} --from {} --seed {}{}",
        draw.from.display(),
        draw.seed,
        draw.count.map(|c| format!(" --count {c}")).unwrap_or_default()
    );
    write_file(&draw.out, render_expert_rules(&drawn, &params.rules.dimensions, &header).as_bytes())?;
    outln!("{} rules written to {}", drawn.rules.len(), draw.out.display());
    Ok(())
}

/// How many steps more than the best an action may take at a rule's state and still be
/// judged correct: a step of the oracle's fine grid is a step of error in its estimate.
pub const DEFAULT_TOLERANCE: usize = 2;

fn check_run(args: &CheckArgs) -> Result<(), CliError> {
    let (environment, params) = args.setup.load()?;
    let params = args.setup.settled(params, environment.as_ref())?;
    let spec = environment.spec();
    let Some(oracle) = registry::entry_of(spec).and_then(|e| e.oracle) else {
        let known: Vec<&str> = registry::entries().filter(|e| e.oracle.is_some()).map(|e| e.id).collect();
        return Err(CliError::Input(format!(
            "experts check: the oracle knows {}'s dynamics only, not {}",
            known.join(" and "),
            spec.name
        )));
    };
    let flag = if args.fix.is_some() { "--fix" } else { "--keep" };
    if let Some(out) = args.fix.as_ref().or(args.keep.as_ref()) {
        super::check_output(out)?;
        super::check_flag_not_input(flag, out, &args.rules)?;
    }
    let experts = load_experts(&args.rules, &params, environment.as_ref())?;
    let half_widths =
        params.episode.observation_grid.as_ref().map_or([0.0, 0.0], |grid| [grid[0].step / 2.0, grid[1].step / 2.0]);
    let judged = oracle(&experts, &spec.actions, half_widths, args.tolerance);
    let force = &params.rules.dimensions[2];
    let names: Vec<&str> =
        spec.actions.iter().map(|&a| force.term_of(a).map_or("?", |(term, _)| term.name.as_str())).collect();
    outln!("line  position  velocity  action  steps to the goal ({})  verdict", names.join(" / "));
    for (rule, judgement) in experts.rules.iter().zip(&judged) {
        let steps: Vec<String> = judgement.steps.iter().map(|s| s.map_or("never".into(), |s| s.to_string())).collect();
        outln!(
            "{:>4}  {:>8}  {:>8}  {:>6}  {:<28}  {}",
            rule.line,
            rule.state[0],
            rule.state[1],
            rule.action,
            steps.join(" / "),
            if judgement.correct { "correct" } else { "wrong" }
        );
    }
    let wrong = judged.iter().filter(|j| !j.correct).count();
    if let Some(out) = &args.fix {
        let mut fixed = experts.clone();
        for (rule, judgement) in fixed.rules.iter_mut().zip(&judged) {
            if let (false, Some(best)) = (judgement.correct, judgement.best()) {
                rule.action = spec.actions[best];
            }
        }
        let header = format!(
            "hfriq experts check {} --tolerance {} --fix: each wrong action replaced by the best one",
            args.rules.display(),
            args.tolerance
        );
        write_file(out, render_expert_rules(&fixed, &params.rules.dimensions, &header).as_bytes())?;
        outln!("{wrong} actions fixed in {}", out.display());
        return Ok(());
    }
    if let Some(out) = &args.keep {
        let mut kept = experts.clone();
        kept.rules = experts.rules.iter().zip(&judged).filter(|(_, j)| j.correct).map(|(r, _)| r.clone()).collect();
        if kept.rules.is_empty() {
            return Err(CliError::Run(format!("{}: no rule is correct, so none is kept", args.rules.display())));
        }
        let header = format!(
            "hfriq experts check {} --tolerance {} --keep: its {} correct rules of {}",
            args.rules.display(),
            args.tolerance,
            kept.rules.len(),
            experts.rules.len()
        );
        write_file(out, render_expert_rules(&kept, &params.rules.dimensions, &header).as_bytes())?;
        outln!("{} correct rules of {} kept in {}", kept.rules.len(), experts.rules.len(), out.display());
        return Ok(());
    }
    outln!("{} of {} rules correct (tolerance {} steps)", judged.len() - wrong, judged.len(), args.tolerance);
    if wrong > 0 { Err(CliError::Run(format!("{wrong} wrong rules"))) } else { Ok(()) }
}
