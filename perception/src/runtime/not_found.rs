//! Why the pipeline found no pose for an object.

use std::fmt;

/// Why an object was not found; the CLI prints its `Display` text as `reason`.
#[derive(Clone, Debug, PartialEq)]
pub enum NotFound {
    /// The segmentation gives no pixel the object's class.
    NotSegmented,
    /// The largest connected segment is under `min_mask_pixels`.
    SegmentTooSmall {
        /// Pixels of the largest connected segment of the class.
        pixels: usize,
        /// `RuntimeConfig::min_mask_pixels`, the smallest segment accepted.
        min_pixels: usize,
    },
    /// The mask has no pixel.
    EmptyMask,
    /// No pixel of the mask has a depth.
    NoValidDepth,
    /// An estimator or refiner output is NaN or a zero quaternion.
    NotAPose,
    /// The final pose fails `ObjectPose`'s checks (the check's message).
    InvalidPose(String),
    /// The depth fit scores the pose above `reject_above` (metres): the measured depth
    /// contradicts it. `Detection::rejected` holds the refused pose and its confidence.
    RejectedByDepthFit {
        /// The best fit's score: mean truncated distance plus the free-space term, metres.
        score: f64,
        /// `DepthFitConfig::reject_above`, metres.
        limit: f64,
    },
}

impl fmt::Display for NotFound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotSegmented => f.write_str("not segmented"),
            Self::SegmentTooSmall { pixels, min_pixels } => write!(
                f,
                "largest segment has {pixels} px, fewer than min_mask_pixels {min_pixels}"
            ),
            Self::EmptyMask => f.write_str("empty mask"),
            Self::NoValidDepth => f.write_str("no valid depth inside the mask"),
            Self::NotAPose => f.write_str("network output is not a pose (NaN or zero quaternion)"),
            Self::InvalidPose(e) => write!(f, "network output is not a pose: {e}"),
            Self::RejectedByDepthFit { score, limit } => write!(
                f,
                "the depth does not confirm the pose: fit score {score:.4} m above {limit:.4} m"
            ),
        }
    }
}
