//! `--mat FILE` of `dasmat trim`, `linearize` and `run`: the result as a MATLAB MAT-file
//! (`docs/file-formats.md`, *MAT-files*), or in FDC 1.3's layout for a `.tri` / `.lin` name.

use crate::fileio::extension;
use crate::fileio::mat::{self, Level, MatVar};
use crate::files::fdc;
use crate::files::linear_model::LinearModelFile;
use crate::files::mat_layout as layout;
use crate::files::operating_point::OperatingPoint;
use std::path::{Path, PathBuf};

/// The MATLAB command that loads `path`: `load('X.mat')`, and `load('X.tri', '-mat')` for a
/// name not ending in `.mat` (MATLAB reads any other name as ASCII without `-mat`). Quotes in
/// the name are doubled, as a MATLAB string needs.
pub fn matlab_load(path: &Path) -> String {
    let name = path.display().to_string().replace('\'', "''");
    if extension(path) == "mat" {
        format!("load('{name}')")
    } else {
        format!("load('{name}', '-mat')")
    }
}

/// The MAT-file flags.
#[derive(clap::Args, Clone, Debug)]
pub struct MatOut {
    /// Also write the result as a MATLAB MAT-file (`load('FILE')` in MATLAB; names and units
    /// included). `trim --mat X.tri` and `linearize --mat X.lin` write FDC 1.3's layout
    /// (level 4) instead (`load('X.tri', '-mat')`).
    #[arg(long, value_name = "FILE")]
    pub mat: Option<PathBuf>,
    /// MAT-file level: 7 (level 5 compressed, MATLAB's default), 6 (level 5 uncompressed) or
    /// 4 (MATLAB 4, as FDC 1.3 read and wrote).
    #[arg(long, value_name = "LEVEL", default_value = "7", requires = "mat")]
    pub mat_level: String,
}

impl MatOut {
    /// The level asked for (checked before any work).
    pub fn level(&self) -> Result<Level, String> {
        Level::parse(&self.mat_level).map_err(|e| format!("--mat-level: {e}"))
    }

    fn check(path: &Path, fdc_ext: &str) -> Result<(), String> {
        match extension(path).as_str() {
            "mat" => Ok(()),
            e if e == fdc_ext => Ok(()),
            _ => Err(format!(
                "--mat {}: give a file name ending in .mat{}",
                path.display(),
                if fdc_ext.is_empty() {
                    String::new()
                } else {
                    format!(" (or .{fdc_ext} for FDC's layout)")
                }
            )),
        }
    }

    /// Checks the flags before any work is done (`fdc_ext`: the FDC extension the command
    /// also writes, or "").
    pub fn validate(&self, fdc_ext: &str) -> Result<(), String> {
        if let Some(p) = &self.mat {
            Self::check(p, fdc_ext)?;
            self.level()?;
        }
        Ok(())
    }

    /// Writes an operating point, if asked; returns the file written.
    pub fn write_operating_point(&self, op: &OperatingPoint) -> Result<Option<PathBuf>, String> {
        let Some(path) = &self.mat else { return Ok(None) };
        if extension(path) == "tri" {
            fdc::write_tri(op, path)?;
        } else {
            mat::write(path, &layout::operating_point_vars(op, ""), self.level()?)?;
        }
        Ok(Some(path.clone()))
    }

    /// Writes a linear model, if asked; returns the file written.
    pub fn write_linear_model(&self, l: &LinearModelFile) -> Result<Option<PathBuf>, String> {
        let Some(path) = &self.mat else { return Ok(None) };
        if extension(path) == "lin" {
            fdc::write_lin(l, path)?;
        } else {
            mat::write(path, &layout::linear_model_vars(l, ""), self.level()?)?;
        }
        Ok(Some(path.clone()))
    }

    /// Writes variables, if asked; returns the file written.
    pub fn write_vars(&self, vars: &[MatVar]) -> Result<Option<PathBuf>, String> {
        let Some(path) = &self.mat else { return Ok(None) };
        mat::write(path, vars, self.level()?)?;
        Ok(Some(path.clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::matlab_load;
    use std::path::Path;

    /// FDC's names need `-mat` (issue 38, item 7); quotes are doubled.
    #[test]
    fn the_load_hint_is_a_command_matlab_runs() {
        assert_eq!(matlab_load(Path::new("cr4560.tri")), "load('cr4560.tri', '-mat')");
        assert_eq!(matlab_load(Path::new("out/lin.LIN")), "load('out/lin.LIN', '-mat')");
        assert_eq!(matlab_load(Path::new("turn.mat")), "load('turn.mat')");
        assert_eq!(matlab_load(Path::new("it's.mat")), "load('it''s.mat')");
    }
}
