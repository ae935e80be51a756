//! "Did you mean": the closest of the valid names to a mistyped one.

/// The candidate closest to `name` by edit distance (transpositions count one), if it is
/// close enough to be what was meant: at most a third of the name's length, and at least 1,
/// edits away. Ties go to the first candidate.
///
/// # Examples
/// ```
/// use hfriq::suggest::closest;
/// assert_eq!(closest("gym-cartpole", ["gym-cart-pole", "gym-acrobot"]), Some("gym-cart-pole"));
/// assert_eq!(closest("prunning.q_tolerance", ["pruning.q_tolerance"]), Some("pruning.q_tolerance"));
/// assert_eq!(closest("walker", ["gym-cart-pole", "gym-acrobot"]), None);
/// ```
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let bound = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(name, c), c))
        .filter(|&(d, _)| d <= bound)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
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
