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
    /// The fitted model faces the camera where the mask shows no object: the mask is a patch
    /// of something larger. `Detection::rejected` holds the refused pose.
    MaskShowsTooLittle {
        /// `mask_support` of the fitted pose.
        support: f64,
        /// `RegionConfig::min_support`.
        min_support: f64,
    },
    /// The fitted pose puts part of the object behind a surface the depth shows (through the
    /// table, behind a wall). `Detection::rejected` holds the refused pose.
    ThroughASurface {
        /// Share of the model's points behind it.
        share: f64,
    },
    /// The depth confirms the object on a region the network labels as something else: its
    /// mean probability of the object there is under `RegionConfig::min_class_probability`
    /// (and others fit the region too). `Detection::rejected` holds the refused pose.
    NetworkDisagrees {
        /// The network's mean probability of the object over the region.
        probability: f64,
    },
    /// The object's mask is mostly a region that the network gives to another object, which
    /// the depth confirms there. `Detection::rejected` holds the refused pose.
    ExplainedByAnother {
        /// The other object's name.
        name: String,
        /// The network's mean probability of the other object over its mask.
        probability: f64,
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
            Self::MaskShowsTooLittle {
                support,
                min_support,
            } => write!(
                f,
                "the mask shows {:.0} % of the fitted model's visible surface, under min_support {:.0} %",
                100.0 * support,
                100.0 * min_support
            ),
            Self::ThroughASurface { share } => write!(
                f,
                "the fitted pose puts {:.0} % of the object through the table or a wall the depth shows",
                100.0 * share
            ),
            Self::NetworkDisagrees { probability } => write!(
                f,
                "a depth region fits it, but the network gives it only {probability:.2} there"
            ),
            Self::ExplainedByAnother { name, probability } => write!(
                f,
                "its pixels are {name}'s (network probability {probability:.2}), confirmed by the depth"
            ),
        }
    }
}
