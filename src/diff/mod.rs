//! Golden-image comparison: perceptual per-pixel difference with antialiasing detection,
//! diff images and reports.
//!
//! OWNER: issue 5.

#[doc(hidden)]
pub struct DiffPlaceholder;
