//! The command line's radio-navigation stations (`dasmat run --runway`, `--vor`, `--dme`):
//! comma-separated numbers into the core's stations, checked as a script's are.

use dasmat_core::math::Vec3;
use dasmat_core::nav::{Dme, NavAids, Runway, Vor, MAX_STATIONS};

fn numbers(flag: &str, s: &str, min: usize, max: usize, form: &str) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--{flag} {s}: expected {form} (numbers separated by commas)"))?;
    if v.len() < min || v.len() > max {
        return Err(format!("--{flag} {s}: expected {form}"));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("--{flag} {s}: {x} is not a finite number"));
    }
    Ok(v)
}

fn too_many(flag: &str) -> String {
    format!("--{flag}: at most {MAX_STATIONS} of them")
}

/// The stations of the flags; `None` when none is given (the aircraft keep their own).
pub fn parse(runways: &[String], vors: &[String], dmes: &[String]) -> Result<Option<NavAids<f64>>, String> {
    if runways.is_empty() && vors.is_empty() && dmes.is_empty() {
        return Ok(None);
    }
    let mut n = NavAids::empty();
    for (i, s) in runways.iter().enumerate() {
        let v = numbers(
            "runway",
            s,
            4,
            6,
            "N,E,ELEVATION_M,HEADING_DEG[,GLIDE_PATH_DEG[,LENGTH_M]]",
        )?;
        let gp = v.get(4).copied().unwrap_or(3.0).to_radians();
        let len = v.get(5).copied().unwrap_or(1000.0);
        let rw = Runway::new(Vec3::new(v[0], v[1], v[2]), v[3].to_radians(), gp, len)
            .map_err(|e| format!("--runway {s}: {e}"))?;
        *n.runways.get_mut(i).ok_or_else(|| too_many("runway"))? = Some(rw);
    }
    for s in vors {
        let v = numbers("vor", s, 3, 5, "N,E,ELEVATION_M[,DECLINATION_DEG[,COURSE_DEG]]")?;
        let pos = Vec3::new(v[0], v[1], v[2]);
        let range = dasmat_core::nav::dme::DEFAULT_RANGE_M;
        let vor = Vor::new(pos, v.get(3).copied().unwrap_or(0.0).to_radians(), range)
            .map_err(|e| format!("--vor {s}: {e}"))?;
        let i = n.vors.iter().position(|x| x.is_none()).ok_or_else(|| too_many("vor"))?;
        n.vors[i] = Some(vor);
        let d = n
            .dmes
            .iter()
            .position(|x| x.is_none())
            .ok_or_else(|| too_many("vor and --dme"))?;
        n.dmes[d] = Some(Dme::new(pos, range).map_err(|e| format!("--vor {s}: {e}"))?);
        if i == 0 {
            let c = v.get(4).copied().unwrap_or(0.0);
            if !(0.0..=360.0).contains(&c) {
                return Err(format!("--vor {s}: the course must be 0 to 360 degrees"));
            }
            n.vor_course = c.to_radians();
        }
    }
    for s in dmes {
        let v = numbers("dme", s, 3, 3, "N,E,ELEVATION_M")?;
        let d = Dme::new(Vec3::new(v[0], v[1], v[2]), dasmat_core::nav::dme::DEFAULT_RANGE_M)
            .map_err(|e| format!("--dme {s}: {e}"))?;
        let i = n.dmes.iter().position(|x| x.is_none()).ok_or_else(|| too_many("dme"))?;
        n.dmes[i] = Some(d);
    }
    n.tuned_ils = n.runways[0].map(|_| 0);
    n.tuned_vor = n.vors[0].map(|_| 0);
    n.tuned_dme = n.dmes[0].map(|_| 0);
    Ok(Some(n))
}
