//! Fresnel reflectance from angles (the paper's section 5), and the selectable model that materials carry.
//!
//! Each function here takes θi in radians and builds an [`Interface`]; a renderer that already has the
//! interface calls the method of the same name on it instead.

use crate::{Interface, Real};
use core::fmt;
use core::str::FromStr;

/// s-polarised reflectance R⊥(θi) (27a).
#[inline]
pub fn r_s<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).r_s()
}

/// p-polarised reflectance R∥(θi) (27b).
#[inline]
pub fn r_p<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).r_p()
}

/// Unpolarised reflectance R(θi) (29a).
#[inline]
pub fn reflectance<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).reflectance()
}

/// Unpolarised transmittance T(θi) = 1 − R(θi) (29b).
#[inline]
pub fn transmittance<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).transmittance()
}

/// Schlick's approximation (30) with R0 from (31).
#[inline]
pub fn schlick<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).schlick()
}

/// The paper's extended Schlick approximation (32).
#[inline]
pub fn schlick2<T: Real>(theta_i: T, eta1: T, eta2: T) -> T {
    Interface::new(theta_i.cos(), eta1, eta2).schlick2()
}

/// Which reflectance a dielectric material uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum FresnelModel {
    /// The exact unpolarised Fresnel equations (27a, 27b, 29a).
    #[default]
    Exact,
    /// Schlick's approximation (30): symmetric in η1, η2, so wrong inside the denser medium.
    Schlick,
    /// The paper's extension of Schlick's approximation (32): correct about TIR.
    Schlick2,
}

impl FresnelModel {
    /// All models, in the order of their names in [`FresnelModel::NAMES`].
    pub const ALL: [FresnelModel; 3] = [
        FresnelModel::Exact,
        FresnelModel::Schlick,
        FresnelModel::Schlick2,
    ];
    /// The accepted names: `exact`, `schlick`, `schlick2`.
    pub const NAMES: [&'static str; 3] = ["exact", "schlick", "schlick2"];

    /// The lower-case name, as accepted by [`FromStr`].
    pub fn name(self) -> &'static str {
        match self {
            FresnelModel::Exact => "exact",
            FresnelModel::Schlick => "schlick",
            FresnelModel::Schlick2 => "schlick2",
        }
    }
}

impl fmt::Display for FresnelModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A Fresnel model name that is not one of [`FresnelModel::NAMES`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown Fresnel model '{found}': expected one of exact, schlick, schlick2")]
pub struct UnknownFresnelModel {
    /// The name that was given.
    pub found: String,
}

impl FromStr for FresnelModel {
    type Err = UnknownFresnelModel;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FresnelModel::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownFresnelModel {
                found: s.to_string(),
            })
    }
}
