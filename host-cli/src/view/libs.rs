//! The JavaScript libraries of the page, embedded at build time by `host-cli/build.rs` from
//! `host-cli/view/node_modules/` (installed by `npm ci` from the pinned `package-lock.json`).
//! When they were not installed, [`AVAILABLE`] is false and every library is empty.

include!(concat!(env!("OUT_DIR"), "/view_libs.rs"));

/// The libraries, or the error that says how to get them.
pub fn require() -> Result<(), String> {
    if AVAILABLE {
        Ok(())
    } else {
        Err("this dasmat was built without the view's JavaScript libraries (three.js, uPlot): run `npm ci` in host-cli/view (Node.js and npm needed, once), then rebuild (`cargo build --release -p dasmat`)".into())
    }
}

/// The installed versions of the libraries (`name@version`), from npm's
/// `node_modules/.package-lock.json`.
pub fn versions() -> Vec<String> {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(VERSIONS) else {
        return vec![];
    };
    let mut out = vec![];
    if let Some(p) = v.get("packages").and_then(|p| p.as_object()) {
        for (k, e) in p {
            if let (Some(name), Some(ver)) = (
                k.strip_prefix("node_modules/"),
                e.get("version").and_then(|x| x.as_str()),
            ) {
                out.push(format!("{name}@{ver}"));
            }
        }
    }
    out
}
