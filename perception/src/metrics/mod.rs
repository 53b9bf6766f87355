//! Pose-quality metrics as the paper reports them: ADD, ADD-S (k-d tree), the
//! YCB-Video toolbox's AUC up to 0.1 m, shares below 2 cm and below 0.1 × diameter, accuracy
//! per occlusion bin, and the BOP results CSV. Distances are metres, scores percentages.

mod auc;
mod bop_results;
mod chart;
mod distance;
mod evaluator;
mod occlusion;

pub use auc::{share_below, ycb_auc, AUC_MAX_DISTANCE};
pub use bop_results::{parse_bop_results, write_bop_results, BopResult};
pub use chart::{write_bar_chart, write_occlusion_chart, BarChart, CHART_HEIGHT, CHART_WIDTH};
pub use distance::ModelPoints;
pub use evaluator::{EvalObject, EvaluationSummary, MetricSummary, OcclusionBin, PoseEvaluator};
pub use occlusion::invisible_surface_percentage;
