//! The environments hfriq ships, each one [`Entry`] in its own file that owns all hfriq
//! knows about it: its name and Gymnasium id, how to make it, its named presets and which of
//! them it trains with (with and without expert rules), the q an expert rule starts with, its
//! built-in expert base, the units of its dimensions, the tile-coding baseline's settings and
//! the oracle that judges expert rules where one exists.
//!
//! As in Gymnasium's registry, a name is all a caller needs: [`make`] builds the environment,
//! [`preset`] its parameters, [`baseline`] the baseline's. An environment hfriq does not ship
//! (a Gymnasium environment driven from Python) has no entry; it trains with [`generic`].
//!
//! Adding an environment is one file here (its dynamics in [`crate::env`]) and one line in
//! `ENTRIES`.

mod acrobot;
mod cart_pole;
mod generic;
mod gym_acrobot;
mod gym_cart_pole;
mod gym_mountain_car;
mod gym_pendulum;
mod gym_shapes;
pub mod mountain_car;
mod reference_shapes;

pub use generic::{generic, generic_dense};

use crate::baseline::TileSarsaParams;
use crate::env::{EnvError, EnvSpec, Environment};
use crate::knowledge::Judgement;
use crate::learn::FriqParams;
use crate::rules::ExpertBase;
use crate::run::LearnError;

/// Every environment hfriq ships, in the order `hfriq env list` shows them.
const ENTRIES: [&Entry; 7] = [
    &mountain_car::ENTRY,
    &cart_pole::ENTRY,
    &acrobot::ENTRY,
    &gym_cart_pole::ENTRY,
    &gym_mountain_car::ENTRY,
    &gym_pendulum::ENTRY,
    &gym_acrobot::ENTRY,
];

/// The unit of a cosine, a sine or a push direction.
pub const DIMENSIONLESS: &str = "dimensionless";

/// One named parameter set of an environment.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Its name (`friq-dense`).
    pub name: &'static str,
    /// Its parameters.
    pub make: fn() -> FriqParams,
}

/// An expert base that ships with hfriq, by the file it came from.
#[derive(Debug, Clone, Copy)]
pub struct BuiltinExperts {
    /// The file, as the project holds it (`experts/gym/cart-pole.rules`).
    pub file: &'static str,
    /// Its text.
    pub text: &'static str,
}

/// Judges each rule of an expert base against an environment's known dynamics: the forces,
/// the half-widths of a grid cell in each state dimension, and how many steps more than the
/// best an action may take.
pub type Oracle = fn(&ExpertBase, &[f64], [f64; 2], usize) -> Vec<Judgement>;

/// All hfriq knows about one environment.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its name (`gym-cart-pole`), the environment's `spec().name`.
    pub id: &'static str,
    /// One line about it, for `hfriq env list`.
    pub about: &'static str,
    /// The Gymnasium id it reproduces (`CartPole-v1`), where it is a Gymnasium task.
    pub gymnasium_id: Option<&'static str>,
    /// A new environment.
    pub make: fn() -> Box<dyn Environment>,
    /// Its presets, the first of them the one `hfriq params` lists first.
    pub presets: &'static [Preset],
    /// The preset it trains with when none is named.
    pub default_preset: &'static str,
    /// The preset it trains with from expert rules when none is named (Mountain car: `hfriq`,
    /// under which a fragment of a correct base pays; docs/results.md).
    pub expert_preset: &'static str,
    /// The Q value an expert rule starts with unless the user sets one, for the expert
    /// preset: added as a rule, the value its action starts with; taught (docs/design.md
    /// §5.7), the value its action is taught.
    pub expert_q: f64,
    /// The expert base that ships with it (Mountain car: Table 1's correct base; the
    /// Gymnasium tasks: `experts/gym/`), used by `experiment compare` and Table 1.
    pub experts: Option<BuiltinExperts>,
    /// The unit of each dimension, by name, where it has one that is known.
    pub units: &'static [(&'static str, &'static str)],
    /// The tile-coding baseline's settings from the `friq` preset's, where they differ from
    /// [`TileSarsaParams::generic`].
    pub baseline: Option<fn(&FriqParams) -> TileSarsaParams>,
    /// The oracle of `hfriq experts check`, where its dynamics are known.
    pub oracle: Option<Oracle>,
}

impl Entry {
    /// The preset named `name`, if the environment has one.
    pub fn preset(&self, name: &str) -> Option<FriqParams> {
        self.presets.iter().find(|p| p.name == name).map(|p| (p.make)())
    }

    /// The unit of dimension `dimension`, where it is known.
    pub fn unit_of(&self, dimension: &str) -> Option<&'static str> {
        self.units.iter().find(|(d, _)| *d == dimension).map(|&(_, unit)| unit)
    }
}

/// Every entry, in the order `hfriq env list` shows them.
pub fn entries() -> impl Iterator<Item = &'static Entry> {
    ENTRIES.iter().copied()
}

/// Names of the environments hfriq ships, in registry order.
pub const ENVIRONMENTS: [&str; ENTRIES.len()] = {
    let mut names = [""; ENTRIES.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = ENTRIES[i].id;
        i += 1;
    }
    names
};

/// The environment `hfriq` trains on when none is named: the paper's benchmark.
pub const DEFAULT_ENVIRONMENT: &str = mountain_car::ID;

/// The entry of `name`.
///
/// # Errors
/// [`EnvError::Unknown`] with the closest name and the list of them.
pub fn entry(name: &str) -> Result<&'static Entry, EnvError> {
    entries().find(|e| e.id == name).ok_or_else(|| {
        // A Gymnasium id (`MountainCar-v0`) names hfriq's twin of it.
        let twin = entries().find(|e| e.gymnasium_id.is_some_and(|g| g.eq_ignore_ascii_case(name)));
        EnvError::Unknown {
            name: name.to_string(),
            suggestion: match twin {
                Some(e) => format!("; Gymnasium's {} is '{}' here", e.gymnasium_id.unwrap_or_default(), e.id),
                None => crate::suggest::did_you_mean(name, ENVIRONMENTS.iter().copied()),
            },
            available: ENVIRONMENTS.join(", "),
        }
    })
}

/// The entry of the environment `spec` describes, if hfriq ships it.
pub fn entry_of(spec: &EnvSpec) -> Option<&'static Entry> {
    entries().find(|e| e.id == spec.name)
}

/// A new environment `name`.
///
/// # Errors
/// [`EnvError::Unknown`] with the closest name and the list of them.
///
/// # Examples
/// ```
/// let env = hfriq::registry::make("gym-cart-pole").unwrap();
/// assert_eq!(env.spec().name, "gym-cart-pole");
/// let e = hfriq::registry::entry("gym-cartpole").unwrap_err().to_string();
/// assert!(e.contains("did you mean 'gym-cart-pole'?"), "{e}");
/// ```
pub fn make(name: &str) -> Result<Box<dyn Environment>, EnvError> {
    entry(name).map(|e| (e.make)())
}

/// Every preset name, in registry order: Mountain car's, then those the others add.
pub fn preset_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    for preset in entries().flat_map(|e| e.presets) {
        if !names.contains(&preset.name) {
            names.push(preset.name);
        }
    }
    names
}

/// The presets defined for the environment `spec` describes (`friq` and `friq-dense` for one
/// hfriq does not ship).
pub fn presets_for(spec: &EnvSpec) -> Vec<&'static str> {
    entry_of(spec).map_or_else(|| vec![GENERIC, GENERIC_DENSE], |e| e.presets.iter().map(|p| p.name).collect())
}

/// The preset name of [`generic`].
const GENERIC: &str = "friq";

/// The preset name of [`generic_dense`], the default of an environment hfriq does not ship.
const GENERIC_DENSE: &str = "friq-dense";

/// The parameters of preset `name` for the environment described by `spec`; for an
/// environment hfriq does not ship, `friq` is [`generic`].
///
/// # Errors
/// [`LearnError::UnknownPreset`] listing the names, [`LearnError::PresetNotForEnv`] listing
/// the environment's, or [`generic`]'s error.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// let p = hfriq::registry::preset("paper", MountainCar::new().spec()).unwrap();
/// assert_eq!((p.update.alpha, p.update.gamma, p.episode.max_steps), (0.5, 0.99, 2000));
/// assert!(hfriq::registry::preset("nope", MountainCar::new().spec()).is_err());
/// ```
pub fn preset(name: &str, spec: &EnvSpec) -> Result<FriqParams, LearnError> {
    let names = preset_names();
    if !names.contains(&name) {
        return Err(LearnError::UnknownPreset {
            name: name.into(),
            // The environment's own presets first; a near miss of another's is still named.
            suggestion: Some(crate::suggest::did_you_mean(name, presets_for(spec)))
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| crate::suggest::did_you_mean(name, names.iter().copied())),
            available: names.join(", "),
        });
    }
    match entry_of(spec) {
        Some(entry) => entry.preset(name).ok_or_else(|| LearnError::PresetNotForEnv {
            preset: name.into(),
            env: spec.name.clone(),
            available: presets_for(spec).join(", "),
        }),
        None if name == GENERIC => generic(spec),
        None if name == GENERIC_DENSE => generic_dense(spec),
        None => Err(LearnError::PresetNotForEnv {
            preset: name.into(),
            env: spec.name.clone(),
            available: presets_for(spec).join(", "),
        }),
    }
}

/// The preset the environment described by `spec` trains with when none is named: its
/// expert preset when it learns from expert rules (`with_experts`), else its default. For
/// an environment hfriq does not ship: `friq-dense` ([`generic_dense`]) where a grid of two
/// points a state dimension has at most 768 rules, else `friq`.
pub fn default_preset(spec: &EnvSpec, with_experts: bool) -> &'static str {
    match entry_of(spec) {
        Some(e) if with_experts => e.expert_preset,
        Some(e) => e.default_preset,
        None if generic::dense_fits(spec) => GENERIC_DENSE,
        None => GENERIC,
    }
}

/// The Q value an expert rule starts with unless the user sets one ([`Entry::expert_q`]);
/// for an environment hfriq does not ship, 10 (above [`generic`]'s corners at 0).
pub fn expert_q(spec: &EnvSpec) -> f64 {
    entry_of(spec).map_or(GENERIC_EXPERT_Q, |e| e.expert_q)
}

/// [`expert_q`] of an environment hfriq does not ship.
const GENERIC_EXPERT_Q: f64 = 10.0;

/// The unit of dimension `dimension` of environment `env`, where it is known.
///
/// # Examples
/// ```
/// assert_eq!(hfriq::registry::unit_of("gym-pendulum", "velocity"), Some("rad/s"));
/// assert_eq!(hfriq::registry::unit_of("mountain-car", "velocity"), Some("m/step"));
/// assert_eq!(hfriq::registry::unit_of("mountain-car", "colour"), None);
/// ```
pub fn unit_of(env: &str, dimension: &str) -> Option<&'static str> {
    entries().find(|e| e.id == env).and_then(|e| e.unit_of(dimension))
}

/// The tile-coding baseline of the environment `spec` describes: its entry's settings, else
/// [`TileSarsaParams::generic`], over the `friq` preset's bounds where the environment has
/// one (`friq-dense` narrows Acrobot's velocities), else its default preset's.
///
/// # Errors
/// [`LearnError::InvalidParameter`] for an environment whose preset cannot be made.
///
/// # Examples
/// ```
/// let env = hfriq::registry::make("gym-cart-pole").unwrap();
/// let params = hfriq::registry::baseline(env.spec()).unwrap();
/// assert_eq!((params.tilings, params.memory, params.epsilon), (8, 4096, 0.1));
/// ```
pub fn baseline(spec: &EnvSpec) -> Result<TileSarsaParams, LearnError> {
    let name = if presets_for(spec).contains(&GENERIC) { GENERIC } else { default_preset(spec, false) };
    let friq = preset(name, spec).map_err(|e| LearnError::param("baseline", format!("{}: {e}", spec.name)))?;
    Ok(match entry_of(spec).and_then(|e| e.baseline) {
        Some(settings) => settings(&friq),
        None => TileSarsaParams::generic(&friq),
    })
}

/// The Gymnasium tasks, in registry order: those `experiment compare` runs.
pub fn gymnasium_tasks() -> Vec<&'static str> {
    entries().filter(|e| e.gymnasium_id.is_some()).map(|e| e.id).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_environment_learns_dense_where_its_coarsest_grid_is_small() {
        use crate::env::{ActionSpace, ObservationDim, Terminal};
        let spec = |dims: usize| EnvSpec {
            name: "my-env".into(),
            observation: (0..dims).map(|k| ObservationDim::new(&format!("x{k}"), -1.0, 1.0)).collect(),
            action_name: "a".into(),
            actions: vec![0.0, 1.0, 2.0],
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Goal,
            time_limit: Some(100),
            reward_scale: 100.0,
        };
        // 2^8 grid states × 3 actions = 768 rules: dense; 2^9 × 3 is more: friq.
        assert_eq!(default_preset(&spec(8), false), "friq-dense");
        assert_eq!(default_preset(&spec(9), false), "friq");
        assert_eq!(presets_for(&spec(2)), ["friq", "friq-dense"]);
        let dense = preset("friq-dense", &spec(2)).unwrap();
        assert!(dense.rules.grid_start && dense.rules.optimistic_start);
        let e = preset("paper", &spec(2)).unwrap_err().to_string();
        assert!(e.contains("friq, friq-dense"), "{e}");
    }

    #[test]
    fn each_entry_makes_the_environment_it_names_and_its_presets_fit_it() {
        for entry in entries() {
            let env = (entry.make)();
            let spec = env.spec();
            assert_eq!(spec.name, entry.id);
            assert!(entry.preset(entry.default_preset).is_some(), "{}", entry.id);
            assert!(entry.preset(entry.expert_preset).is_some(), "{}", entry.id);
            for p in entry.presets {
                (p.make)().check_for(spec).unwrap_or_else(|e| panic!("{} {}: {e}", entry.id, p.name));
            }
            let dims = (p_dims(entry), spec.observation.len() + 1);
            assert_eq!(dims.0, dims.1, "{}", entry.id);
            for (dimension, _) in entry.units {
                let default = (entry.presets[0].make)();
                assert!(default.rules.dimensions.iter().any(|d| d.name == *dimension), "{}: {dimension}", entry.id);
            }
            baseline(spec).unwrap().check(spec.observation.len()).unwrap();
        }
    }

    fn p_dims(entry: &Entry) -> usize {
        (entry.presets[0].make)().rules.dimensions.len()
    }

    #[test]
    fn a_mistyped_or_misplaced_preset_is_named_with_what_would_do() {
        let car = make("mountain-car").unwrap();
        let e = preset("friq-refrence", car.spec()).unwrap_err().to_string();
        assert!(e.contains("did you mean 'friq-reference'?"), "{e}");
        // A near miss of a preset of another environment is named too.
        let pole = make("gym-cart-pole").unwrap();
        let e = preset("friq-referenc", pole.spec()).unwrap_err().to_string();
        assert!(e.contains("did you mean 'friq-reference'?"), "{e}");
        let e = preset("friq-dens", pole.spec()).unwrap_err().to_string();
        assert!(e.contains("did you mean 'friq-dense'?"), "{e}");
        let e = preset("friq-dense", car.spec()).unwrap_err().to_string();
        assert!(e.contains("its presets: friq-reference, friq-reference-plain, paper, paper-normalised, hfriq"), "{e}");
        assert_eq!(
            preset_names(),
            ["friq-reference", "friq-reference-plain", "paper", "paper-normalised", "hfriq", "friq", "friq-dense"]
        );
    }

    #[test]
    fn an_unknown_environment_is_named_with_the_closest() {
        let e = make("gym-cartpole").err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("did you mean 'gym-cart-pole'?") && e.contains("available: mountain-car, "), "{e}");
        let e = make("acrobot-v1").err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("Gymnasium's Acrobot-v1 is 'gym-acrobot' here"), "{e}");
    }
}
