//! The problem file as written (docs/problem-files.md), before validation. Every value that validation
//! can reject is `Spanned`, so that its error points at the line and column.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::Spanned;

/// A list of contacts, each located.
pub type RollerList = Spanned<Vec<Spanned<RollerSpec>>>;
/// Explicit roller speeds: rows of numbers, each located.
pub type SpeedRows = Spanned<Vec<Spanned<Vec<Spanned<f64>>>>>;
/// The two ways to give a layout (exactly one must be present).
pub type LayoutParts<'a> = (&'a Option<RollerList>, &'a Option<Spanned<SymmetricSpec>>);

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileSpec {
    pub name: Option<String>,
    pub sphere: Spanned<SphereSpec>,
    pub model: Option<ModelSpec>,
    pub commands: Option<Spanned<CommandsSpec>>,
    pub layout: Option<Spanned<LayoutSpec>>,
    pub candidates: Option<Spanned<Vec<Spanned<CandidateSpec>>>>,
    pub design: Option<Spanned<DesignSpec>>,
    pub tolerances: Option<Spanned<TolerancesSpec>>,
}

/// `tolerances:` (top level and `design.tolerances`): ± bounds shared by every contact, the
/// radius bound, the distribution, common mode.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TolerancesSpec {
    pub azimuth: Option<Spanned<f64>>,
    pub elevation: Option<Spanned<f64>>,
    pub tilt: Option<Spanned<f64>>,
    pub weight: Option<Spanned<f64>>,
    pub radius: Option<Spanned<f64>>,
    pub distribution: Option<Spanned<String>>,
    pub common: Option<Spanned<bool>>,
}

/// `rollers[i].tolerances`: one contact's bounds over the section's.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollerTolerancesSpec {
    pub azimuth: Option<Spanned<f64>>,
    pub elevation: Option<Spanned<f64>>,
    pub tilt: Option<Spanned<f64>>,
    pub weight: Option<Spanned<f64>>,
}

/// `design.robust:` what a robust design minimises over its tolerance box.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustSpec {
    pub statistic: Option<Spanned<String>>,
    pub samples: Option<Spanned<i64>>,
}

/// `design:` a layout template with free ranges, constraints, objective and solver.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    pub rollers: Option<RollerList>,
    pub symmetric: Option<Spanned<SymmetricSpec>>,
    pub constraints: Option<ConstraintsSpec>,
    pub objective: Option<Spanned<String>>,
    pub solver: Option<SolverSpec>,
    pub tolerances: Option<Spanned<TolerancesSpec>>,
    pub robust: Option<Spanned<RobustSpec>>,
}

impl DesignSpec {
    /// The layout part.
    pub fn layout(&self) -> LayoutParts<'_> {
        (&self.rollers, &self.symmetric)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintsSpec {
    pub holding: Option<Spanned<AngleSpec>>,
    pub min_separation: Option<Spanned<f64>>,
    pub min_transmission: Option<Spanned<f64>>,
    pub max_roller_speed_ratio: Option<Spanned<f64>>,
    pub max_condition: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSpec {
    pub method: Option<Spanned<String>>,
    pub iterations: Option<Spanned<i64>>,
    pub population: Option<Spanned<i64>>,
    pub restarts: Option<Spanned<i64>>,
    pub seed: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    pub radius: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    pub slip: Option<Spanned<String>>,
    pub drive: Option<Spanned<String>>,
    pub creep_speed: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandsSpec {
    pub speed: Option<Spanned<f64>>,
    pub spin: Option<Spanned<SpinSpec>>,
    pub headings: Option<Spanned<HeadingsSpec>>,
    pub roller_speeds: Option<SpeedRows>,
}

/// `spin:` a number (rad/s), a list of numbers, or `free`.
#[derive(Debug)]
pub enum SpinSpec {
    Value(f64),
    List(Vec<Spanned<f64>>),
    Free,
}

/// `headings:` a sweep, a list, or `all`.
#[derive(Debug)]
pub enum HeadingsSpec {
    All,
    List(Vec<f64>),
    Sweep(SweepSpec),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub from: Option<Spanned<f64>>,
    pub to: Option<Spanned<f64>>,
    pub count: Spanned<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutSpec {
    pub rollers: Option<RollerList>,
    pub symmetric: Option<Spanned<SymmetricSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CandidateSpec {
    pub name: Option<String>,
    pub rollers: Option<RollerList>,
    pub symmetric: Option<Spanned<SymmetricSpec>>,
}

impl CandidateSpec {
    /// The layout part of a candidate.
    pub fn layout(&self) -> LayoutParts<'_> {
        (&self.rollers, &self.symmetric)
    }
}

impl LayoutSpec {
    /// The layout part, as for a candidate.
    pub fn layout(&self) -> LayoutParts<'_> {
        (&self.rollers, &self.symmetric)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RollerSpec {
    pub azimuth: Spanned<AngleSpec>,
    pub elevation: Spanned<AngleSpec>,
    pub tilt: Option<Spanned<AngleSpec>>,
    pub kind: Option<Spanned<String>>,
    pub weight: Option<Spanned<f64>>,
    pub tolerances: Option<Spanned<RollerTolerancesSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SymmetricSpec {
    pub count: Spanned<i64>,
    pub azimuth: Option<Spanned<AngleSpec>>,
    pub elevation: Spanned<AngleSpec>,
    pub tilt: Option<Spanned<AngleSpec>>,
    pub kind: Option<Spanned<String>>,
    pub weight: Option<Spanned<f64>>,
}

/// An angle in degrees, or a free range `[lo, hi]` (only meaningful under `design:`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AngleSpec {
    Fixed(f64),
    Range(f64, f64),
}

impl<'de> Deserialize<'de> for AngleSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = AngleSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an angle in degrees or a range [lo, hi]")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<AngleSpec, E> {
                Ok(AngleSpec::Fixed(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<AngleSpec, E> {
                Ok(AngleSpec::Fixed(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<AngleSpec, E> {
                Ok(AngleSpec::Fixed(x as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<AngleSpec, A::Error> {
                let lo: f64 = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(0, &self))?;
                let hi: f64 = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(1, &self))?;
                if seq.next_element::<f64>()?.is_some() {
                    return Err(de::Error::custom("a range has exactly two numbers [lo, hi]"));
                }
                Ok(AngleSpec::Range(lo, hi))
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for SpinSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SpinSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a spin in rad/s, a list of spins or `free`")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<SpinSpec, A::Error> {
                let mut list = Vec::new();
                while let Some(x) = seq.next_element::<Spanned<f64>>()? {
                    list.push(x);
                }
                Ok(SpinSpec::List(list))
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<SpinSpec, E> {
                Ok(SpinSpec::Value(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<SpinSpec, E> {
                Ok(SpinSpec::Value(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<SpinSpec, E> {
                Ok(SpinSpec::Value(x as f64))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<SpinSpec, E> {
                match s {
                    "free" => Ok(SpinSpec::Free),
                    _ => Err(E::custom(super::words::must_be("spin", s))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl<'de> Deserialize<'de> for HeadingsSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = HeadingsSpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("{from, to, count}, a list of headings in degrees, or `all`")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<HeadingsSpec, E> {
                match s {
                    "all" => Ok(HeadingsSpec::All),
                    _ => Err(E::custom(super::words::must_be("headings", s))),
                }
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<HeadingsSpec, A::Error> {
                let mut list = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    list.push(x);
                }
                Ok(HeadingsSpec::List(list))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<HeadingsSpec, A::Error> {
                SweepSpec::deserialize(de::value::MapAccessDeserializer::new(map)).map(HeadingsSpec::Sweep)
            }
        }
        d.deserialize_any(V)
    }
}
