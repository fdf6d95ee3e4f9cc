//! Named media and their indices of refraction: Mitsuba 3's table of dielectric indices (so scene files
//! that name a medium mean the same number here), plus `glass` = 1.5, the paper's crown glass.

/// Every named medium with its index of refraction, in Mitsuba 3's order, then snell's additions.
pub const MEDIA: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.00004),
    ("hydrogen", 1.00013),
    ("air", 1.00028),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
    // snell's own: the paper's crown glass.
    ("glass", 1.5),
];

/// The index of a named medium (exact, lower-case names as in [`MEDIA`]).
pub fn lookup(name: &str) -> Option<f64> {
    MEDIA.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
}

/// Why an index of refraction could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IndexError {
    /// Neither a number nor a known medium.
    #[error(
        "'{found}' is neither a number nor a known medium (known: {})",
        names()
    )]
    Unknown {
        /// What was given.
        found: String,
    },
    /// A number that is not a usable index: zero, negative, NaN or infinite.
    #[error("index of refraction must be a finite number > 0, found {found}")]
    NotPositive {
        /// What was given.
        found: String,
    },
}

fn names() -> String {
    MEDIA.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
}

/// Reads an index of refraction: a positive finite number (`1.5`) or a medium name (`water`).
pub fn parse_index(s: &str) -> Result<f64, IndexError> {
    let s = s.trim();
    if let Some(v) = lookup(s) {
        return Ok(v);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(_) => Err(IndexError::NotPositive {
            found: s.to_string(),
        }),
        Err(_) => Err(IndexError::Unknown {
            found: s.to_string(),
        }),
    }
}
