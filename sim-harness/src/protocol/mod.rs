//! The 60-grasp protocol of the paper: table configurations, attempts, judging and the report.

pub mod report;
