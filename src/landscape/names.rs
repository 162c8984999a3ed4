//! The names of a design's parameters on the command line and in maps: `elevation`, `tilt`,
//! `azimuth` of a symmetric template; `rollers[0].tilt` (0-based, as the YAML list) when
//! every contact has its own angles. `roller 1 tilt`, the name reports print, is accepted too.

use crate::design::{Angle, Design, RollerTemplate, Template};

use super::LandscapeError;

/// One free parameter of a design.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its position in [`Design::bounds`] and in a parameter vector.
    pub index: usize,
    /// Its name (`elevation`, `rollers[1].tilt`).
    pub name: String,
    /// Its range [lo, hi] (radians).
    pub range: (f64, f64),
}

/// Every angle of the template, free or fixed: (name, other accepted name, angle).
fn angles(design: &Design) -> Vec<(String, String, Angle)> {
    let of = |t: &RollerTemplate| [("azimuth", t.azimuth), ("elevation", t.elevation), ("tilt", t.tilt)];
    match &design.template {
        Template::Symmetric { first, .. } => of(first).into_iter().map(|(n, a)| (n.into(), n.into(), a)).collect(),
        Template::Rollers(list) => list
            .iter()
            .enumerate()
            .flat_map(|(i, t)| {
                of(t).into_iter().map(move |(n, a)| (format!("rollers[{i}].{n}"), format!("roller {} {n}", i + 1), a))
            })
            .collect(),
    }
}

/// The free parameters of a design, in the order of [`Design::bounds`].
pub fn parameters(design: &Design) -> Vec<Parameter> {
    angles(design)
        .into_iter()
        .filter_map(|(name, _, a)| match a {
            Angle::Free(lo, hi) => Some((name, (lo, hi))),
            Angle::Fixed(_) => None,
        })
        .enumerate()
        .map(|(index, (name, range))| Parameter { index, name, range })
        .collect()
}

/// The free parameter called `name` (either form).
pub fn find(design: &Design, name: &str) -> Result<Parameter, LandscapeError> {
    let free = || {
        let list: Vec<String> = parameters(design).into_iter().map(|p| p.name).collect();
        if list.is_empty() { "none".to_string() } else { list.join(", ") }
    };
    let mut index = 0;
    for (canonical, alias, angle) in angles(design) {
        match angle {
            Angle::Free(lo, hi) if canonical == name || alias == name => {
                return Ok(Parameter { index, name: canonical, range: (lo, hi) });
            }
            Angle::Fixed(_) if canonical == name || alias == name => {
                return Err(LandscapeError::Fixed { name: name.into(), free: free() });
            }
            Angle::Free(..) => index += 1,
            Angle::Fixed(_) => {}
        }
    }
    Err(LandscapeError::Unknown { name: name.into(), free: free() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::CommandSet;
    use crate::geometry::{Layout, Roller};
    use crate::model::Model;

    #[test]
    fn names_follow_the_yaml_and_the_reports() {
        let layout = Layout::symmetric(0.1, 2, Roller::new(0.0, 0.5, 0.0));
        let (design, _) =
            super::super::free_layout(&layout, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 4), Model::default());
        let names: Vec<String> = parameters(&design).into_iter().map(|p| p.name).collect();
        assert_eq!(names.len(), 6);
        assert_eq!(names[4], "rollers[1].elevation");
        assert_eq!(find(&design, "roller 2 elevation").unwrap().index, 4);
        assert!(matches!(find(&design, "rollers[2].tilt"), Err(LandscapeError::Unknown { .. })));
    }
}
