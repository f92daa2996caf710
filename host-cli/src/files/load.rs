//! An operating point or a linear model read from any of its formats, chosen by the file's
//! extension: the project's JSON, a MAT-file (level 4 or 5) or FDC 1.3's `.tri` and `.lin`.
//! The formats' readers are in their own files; this is the one place that picks among them.

use super::linear_model::{self, LinearModelFile};
use super::operating_point::{self, OperatingPoint};
use super::{fdc, mat_layout};
use crate::model::Model;
use std::path::Path;

impl OperatingPoint {
    /// Reads and checks a file: format, version, aircraft, vector sizes and names, finite values.
    /// A `.mat` file (level 4 or 5, `docs/file-formats.md`, *MAT-files*) and an FDC 1.3 `.tri`
    /// file are read by their extension; anything else as JSON.
    pub fn load<A: Model<N, M>, const N: usize, const M: usize>(path: &Path, ac: &A) -> Result<Self, String> {
        let shown = path.display().to_string();
        let op: Self = match crate::fileio::extension(path).as_str() {
            "mat" => mat_layout::operating_point_from(&crate::fileio::mat::read(path)?, &shown)?,
            "tri" => fdc::read_tri(path, ac)?,
            "lin" => {
                return Err(format!(
                    "{shown}: an FDC .lin file is a linear model, not an operating point (`dasmat modes {shown}` shows its modes)"
                ))
            }
            _ => crate::fileio::read_json(path, operating_point::FORMAT)?,
        };
        op.verify(path, ac)
    }
}

impl LinearModelFile {
    /// Reads a linear-model file and checks its shape.
    /// A `.mat` file (level 4 or 5) and an FDC 1.3 `.lin` file are read by their extension;
    /// anything else as JSON.
    pub fn load(path: &Path) -> Result<Self, String> {
        let shown = path.display().to_string();
        let l: Self = match crate::fileio::extension(path).as_str() {
            "mat" => mat_layout::linear_model_from(&crate::fileio::mat::read(path)?, &shown)?,
            "lin" => fdc::read_lin(path)?,
            "tri" => {
                return Err(format!(
                    "{shown}: an FDC .tri file is an operating point, not a linear model: linearize about it with `dasmat linearize --from {shown}`"
                ))
            }
            _ => crate::fileio::read_json(path, linear_model::FORMAT)?,
        };
        l.verify(path)
    }
}
