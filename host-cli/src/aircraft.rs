//! The aircraft the host knows by name: the built-in ones and definition files by path.

use crate::definition::native::{self, Definition};
use crate::model::AnyAircraft;
use crate::names::suggest;
use dasmat_core::aircraft::beaver::{beaver, beaver_lagged};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Names of the known aircraft.
pub const NAMES: [&str; 2] = ["beaver", "beaver-lagged"];

/// Default time constant of the Beaver's manifold-pressure lag (s).
pub const BEAVER_LAG_S: f64 = 0.5;

/// The folder of the built-in aircraft definition files: `$DASMAT_AIRCRAFT_DIR`, else
/// `aircraft/` of the project.
pub fn builtin_dir() -> PathBuf {
    std::env::var_os("DASMAT_AIRCRAFT_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
            crate_dir.parent().unwrap_or(crate_dir).join("aircraft")
        })
}

/// The built-in definition files: (name, path), sorted by name.
pub fn builtin_files() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(builtin_dir())
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| Some((p.file_stem()?.to_str()?.to_string(), p)))
        .collect();
    out.sort();
    out
}

/// The aircraft called `name`, or an error naming the known ones and the nearest.
///
/// - `beaver`: the FDC DHC-2 Beaver (static engine), the hand-written reference model;
/// - `beaver-lagged`: the same with a first-order manifold-pressure lag (τ = 0.5 s), an engine
///   state;
/// - a path to a definition file (`*.toml`), or the name of a built-in one in
///   [`builtin_dir`] (`f16`, …).
pub fn lookup(name: &str) -> Result<AnyAircraft, String> {
    match name.to_ascii_lowercase().as_str() {
        "beaver" | "dhc-2" | "dhc2" => return Ok(AnyAircraft::Beaver(Box::new(beaver()))),
        "beaver-lagged" => return Ok(AnyAircraft::BeaverLagged(Box::new(beaver_lagged(BEAVER_LAG_S)))),
        _ => {}
    }
    if name.ends_with(".toml") || name.contains('/') || name.contains('\\') {
        return load(Path::new(name)).map(|x| x.1);
    }
    let files = builtin_files();
    if let Some((_, p)) = files.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)) {
        return load(p).map(|x| x.1);
    }
    let mut names: Vec<&str> = NAMES.to_vec();
    names.extend(files.iter().map(|(n, _)| n.as_str()));
    Err(format!(
        "unknown aircraft `{name}`{}; the known aircraft are: {} (or give the path of a definition file, *.toml)",
        suggest(name, &names),
        names.join(", ")
    ))
}

/// The Beaver with a dynamic engine of time constant `tau` (s).
pub fn beaver_with_engine_lag(tau: f64) -> Result<AnyAircraft, String> {
    if !(tau.is_finite() && tau > 0.0) {
        return Err(format!("the engine time constant must be positive, got {tau}"));
    }
    Ok(AnyAircraft::BeaverLagged(Box::new(beaver_lagged(tau))))
}

/// Resolves a name or path to a definition file.
pub fn definition_path(name: &str) -> Result<PathBuf, String> {
    if name.ends_with(".toml") || name.contains('/') || name.contains('\\') {
        return Ok(PathBuf::from(name));
    }
    let files = builtin_files();
    files
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, p)| p.clone())
        .ok_or_else(|| {
            let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
            format!(
                "no definition file `{name}`{}; the built-in ones are: {}",
                suggest(name, &names),
                names.join(", ")
            )
        })
}

type Cache = Mutex<HashMap<(std::path::PathBuf, u64), (Definition, AnyAircraft)>>;

/// Aircraft name → the definition file it was loaded from (absolute), for every file loaded.
fn files() -> &'static Mutex<HashMap<String, String>> {
    static FILES: OnceLock<Mutex<HashMap<String, String>>> = OnceLock::new();
    FILES.get_or_init(Default::default)
}

/// The definition file the aircraft `name` was loaded from in this process, if any.
pub fn file_of(name: &str) -> Option<String> {
    files().lock().ok()?.get(name).cloned()
}

fn hash(bytes: &[u8]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    bytes.hash(&mut h);
    h.finish()
}

/// Loads (or takes from the cache) the aircraft in the definition file `path`, with its
/// compiled definition.
pub fn load(path: &Path) -> Result<(Definition, AnyAircraft), String> {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    let key = (path.to_path_buf(), hash(&bytes));
    let cache = CACHE.get_or_init(Default::default);
    if let Some(hit) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return Ok(hit);
    }
    let def = native::load(path).map_err(|p| p.to_string().trim_end().to_string())?;
    let ac = AnyAircraft::from_definition(&def)?;
    if let (Ok(abs), Ok(mut f)) = (std::fs::canonicalize(path), files().lock()) {
        f.insert(def.name.clone(), abs.display().to_string());
    }
    if let Ok(mut c) = cache.lock() {
        c.insert(key, (def.clone(), ac.clone()));
    }
    Ok((def, ac))
}
