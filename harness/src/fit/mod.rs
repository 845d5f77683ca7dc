//! Fitting simulated to measured flights (paper §2.2, Table 1, appendix Table 2).
//!
//! For each measured flight the simulator is run N times from the same release point and
//! condition, the runs are averaged into a mean route, the mean route is aligned with the measured
//! track by banded 3D DTW and the fit is scored by the MAE along the warping path and R².

pub mod dtw;
pub mod mean_route;
pub mod metrics;
