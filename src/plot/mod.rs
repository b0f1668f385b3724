//! 2D curve plots drawn with tiny-skia: Bezier and Catmull-Rom curves, control polygons,
//! de Casteljau constructions, channel plots of a scene.
//!
//! OWNER: issue 4.

#[doc(hidden)]
pub struct PlotPlaceholder;
