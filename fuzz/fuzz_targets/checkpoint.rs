//! Any bytes given to the checkpoint reader give a checkpoint or a located error, never a
//! panic; an accepted checkpoint either rebuilds its trainer (its rule base checked against its
//! parameters and environment) or fails with an error, and writes back to text it reads again.
#![no_main]

use hfriq::env;
use hfriq::learn::Checkpoint;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("checkpoint.json");
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(checkpoint) = Checkpoint::parse(text, path) else { return };
    if let Ok(environment) = registry::make(&checkpoint.env)
        && checkpoint.check_environment(path, environment.as_ref()).is_ok()
    {
        let spec = environment.spec();
        let _ = checkpoint.trainer(path, spec.observation.len(), &spec.actions);
    }
    let again = serde_json::to_string(&checkpoint).expect("a checkpoint writes");
    Checkpoint::parse(&again, path).expect("a written checkpoint reads");
});
