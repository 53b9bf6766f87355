//! The length unit of a mesh or dataset file; memory is always in metres.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use densegrasp_core::{DataError, Result};

/// Unit of the coordinates in a file. Config strings: `"m"` and `"mm"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LengthUnit {
    /// Coordinates in metres (`"m"`), as in the YCB-Video meshes.
    #[serde(rename = "m")]
    Metres,
    /// Coordinates in millimetres (`"mm"`), as in BOP model files.
    #[serde(rename = "mm")]
    Millimetres,
}

impl LengthUnit {
    /// Metres in one unit: multiply file values by this to get metres.
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Self::Metres => 1.0,
            Self::Millimetres => 1e-3,
        }
    }

    /// Parses a config value; an unknown unit is an error naming `field`.
    pub fn parse(field: &str, text: &str) -> Result<Self> {
        text.parse()
            .map_err(|message: String| DataError::invalid(field, message))
    }

    /// The config string of the unit: `"m"` or `"mm"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Metres => "m",
            Self::Millimetres => "mm",
        }
    }
}

impl FromStr for LengthUnit {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "m" => Ok(Self::Metres),
            "mm" => Ok(Self::Millimetres),
            other => Err(format!(
                "unknown length unit `{other}` (expected `m` or `mm`)"
            )),
        }
    }
}

impl fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    struct MeshEntry {
        #[allow(dead_code)]
        path: String,
        #[allow(dead_code)]
        unit: LengthUnit,
    }

    #[test]
    fn config_strings_map_to_scales() {
        let m: LengthUnit = serde_saphyr::from_str("mm").unwrap();
        assert_eq!(m, LengthUnit::Millimetres);
        assert_eq!(m.metres_per_unit(), 1e-3);
        assert_eq!(
            LengthUnit::parse("unit", "m").unwrap().metres_per_unit(),
            1.0
        );
        assert_eq!(
            serde_json::to_string(&LengthUnit::Millimetres).unwrap(),
            "\"mm\""
        );
    }

    #[test]
    fn unknown_unit_names_the_field() {
        let err = LengthUnit::parse("objects[2].unit", "cm")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("objects[2].unit") && err.contains("`cm`"),
            "{err}"
        );
        let err = serde_saphyr::from_str::<MeshEntry>("path: a.ply\nunit: cm\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("unit") && err.contains("cm"), "{err}");
    }
}
