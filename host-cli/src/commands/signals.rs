//! `dasmat signals`: the observation-output catalogue.

use dasmat_core::outputs::SIGNALS;

/// Flags of `dasmat signals`.
#[derive(clap::Args)]
pub struct Args {
    /// Only the signals of this group (e.g. `airdata`, `accelerations_cg`; `nesc`: the outputs of
    /// the rotating-Earth runs under the NESC check cases' names, with the signal each aliases).
    #[arg(long)]
    group: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Prints the catalogue.
pub fn run(a: &Args) -> Result<(), String> {
    if a.group.as_deref() == Some("nesc") {
        return nesc(a.json);
    }
    let groups: Vec<&str> = {
        let mut g: Vec<&str> = SIGNALS.iter().map(|s| s.group.name()).collect();
        g.dedup();
        g
    };
    if let Some(want) = &a.group {
        if !groups.contains(&want.as_str()) {
            return Err(format!("unknown group `{want}`; the groups are: {}", groups.join(", ")));
        }
    }
    let chosen: Vec<_> = SIGNALS
        .iter()
        .filter(|s| a.group.as_deref().is_none_or(|g| s.group.name() == g))
        .collect();
    if a.json {
        let v: Vec<_> = chosen
            .iter()
            .map(|s| serde_json::json!({"name": s.name, "unit": s.unit, "group": s.group.name(), "description": s.description}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?);
        return Ok(());
    }
    let mut last = "";
    for s in &chosen {
        if s.group.name() != last {
            last = s.group.name();
            println!("\n[{last}]");
        }
        println!("  {:<14} {:<9} {}", s.name, s.unit, s.description);
    }
    println!(
        "\n{} signals in {} groups",
        chosen.len(),
        if a.group.is_some() { 1 } else { groups.len() }
    );
    Ok(())
}

/// The NESC check cases' output names (`dasmat nesc` writes them), with the catalogue signal
/// each is an alias of.
fn nesc(json: bool) -> Result<(), String> {
    use dasmat_core::outputs::nesc::NESC_OUTPUTS;
    if json {
        let v: Vec<_> = NESC_OUTPUTS
            .iter()
            .map(|s| serde_json::json!({"name": s.name, "unit": s.unit, "alias_of": s.alias_of, "description": s.description}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?);
        return Ok(());
    }
    println!("[nesc] (dasmat nesc; alias of the catalogue signal in parentheses)");
    for s in NESC_OUTPUTS {
        let alias = s.alias_of.map(|a| format!(" (= {a})")).unwrap_or_default();
        println!("  {:<34} {:<9} {}{alias}", s.name, s.unit, s.description);
    }
    println!("\n{} NESC outputs", NESC_OUTPUTS.len());
    Ok(())
}
