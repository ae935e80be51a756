//! "Did you mean": the closest of the valid names to a mistyped one.

/// The candidate closest to `name` by edit distance (transpositions count one, case none), if
/// it is close enough to be what was meant: at most a third of the name's length, and at least
/// 1, edits away; else the shortest candidate that `name` (three letters or more) begins, if
/// every other candidate it begins extends that one. Ties go to the first candidate.
///
/// # Examples
/// ```
/// use hfriq::suggest::closest;
/// assert_eq!(closest("gym-cartpole", ["gym-cart-pole", "gym-acrobot"]), Some("gym-cart-pole"));
/// assert_eq!(closest("prunning.q_tolerance", ["pruning.q_tolerance"]), Some("pruning.q_tolerance"));
/// assert_eq!(closest("walker", ["gym-cart-pole", "gym-acrobot"]), None);
/// assert_eq!(closest("FRIQ-REFERENCE", ["friq", "friq-reference"]), Some("friq-reference"));
/// assert_eq!(closest("friq-ref", ["friq", "friq-dense", "friq-reference"]), Some("friq-reference"));
/// assert_eq!(closest("gym", ["gym-acrobot", "gym-cart-pole"]), None, "no one of them is meant");
/// ```
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let candidates: Vec<&str> = candidates.into_iter().collect();
    let bound = (name.chars().count() / 3).max(1);
    // Case does not count (`FRIQ-REFERENCE`), and a name that begins only one candidate
    // (`friq-ref`) means it, however much shorter.
    let lower = name.to_lowercase();
    let near = candidates
        .iter()
        .map(|c| (strsim::damerau_levenshtein(&lower, &c.to_lowercase()), *c))
        .filter(|&(d, _)| d <= bound)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c);
    near.or_else(|| {
        let starting: Vec<&str> =
            candidates.iter().copied().filter(|c| lower.len() >= 3 && c.to_lowercase().starts_with(&lower)).collect();
        // The shortest, where every other one extends it (`friq-reference`, not `gym-acrobot`
        // of all `gym-…`).
        let shortest = starting.iter().copied().min_by_key(|c| c.len())?;
        starting.iter().all(|c| c.starts_with(shortest)).then_some(shortest)
    })
}

/// `"; did you mean 'x'?"` when a candidate is close to `name`, else nothing: the tail of an
/// error message.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    closest(name, candidates).map(|c| format!("; did you mean '{c}'?")).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_far_from_every_candidate_gets_no_suggestion_and_an_exact_one_itself() {
        assert_eq!(closest("x", ["gym-pendulum"]), None);
        assert_eq!(closest("paper", ["paper", "paper-normalised"]), Some("paper"));
        assert_eq!(did_you_mean("frik", ["friq", "friq-dense"]), "; did you mean 'friq'?");
        assert_eq!(did_you_mean("zzzz", ["friq"]), "");
    }
}
