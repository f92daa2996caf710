//! The project's own files: operating points (trims) and linear models, as JSON with a
//! documented schema (`docs/file-formats.md`), linear models also as CSV matrices; FDC's files;
//! mode subsets; the MAT-file layout of runs, trims and linear models. They are written with
//! `fileio`'s atomic writes.

pub mod fdc;
pub mod linear_model;
pub mod load;
pub mod mat_layout;
pub mod mode_subset;
pub mod operating_point;
