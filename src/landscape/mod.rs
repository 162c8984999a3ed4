//! Landscape maps (docs/models.md, "Landscape maps"): a design's objective and feasibility
//! over a grid of two of its free parameters, or along one, the others held at given values
//! (the best layout's, as a rule).
//!
//! Every point is scored by [`Design::evaluate`], the same function the search minimises, so
//! a cell is feasible exactly when `optimize` would accept its layout, and its objective is
//! the one `optimize` reports. The grid runs in parallel (rayon), one row per task.

mod names;

use rayon::prelude::*;

use crate::commands::CommandSet;
use crate::design::{Angle, Constraint, Constraints, Design, Objective, RollerTemplate, SolverSettings, Template};
use crate::geometry::Layout;
use crate::model::Model;
use crate::names::Keyword;
pub use names::{Parameter, find, parameters};

/// Most grid points along one axis (`map --resolution`).
pub const MAX_RESOLUTION: usize = 2001;

/// A landscape that cannot be drawn as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LandscapeError {
    /// A name that is no angle of the design's template.
    #[error("`{name}` is not a parameter of the design; its free parameters are {free}")]
    Unknown { name: String, free: String },
    /// An angle the template fixes.
    #[error("`{name}` is fixed in the design's template, not free; its free parameters are {free}")]
    Fixed { name: String, free: String },
    /// The same parameter on both axes.
    #[error("the two axes are both `{name}`; give two different free parameters")]
    SameAxes { name: String },
    /// A resolution of 0 or above [`MAX_RESOLUTION`].
    #[error("the resolution must be within 1..={MAX_RESOLUTION} points per axis, found {found}")]
    Resolution { found: usize },
    /// A held value outside the parameter's range.
    #[error("`{name}` = {value}° lies outside its range [{lo}°, {hi}°]")]
    OutOfRange { name: String, value: f64, lo: f64, hi: f64 },
}

/// One axis of a map: a free parameter and the values it takes (radians), its range in
/// `resolution` equal steps (one point: the middle of the range).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The parameter.
    pub parameter: Parameter,
    /// The grid values (radians), ascending.
    pub values: Vec<f64>,
}

impl Axis {
    /// `n` equally spaced values over the parameter's range, both ends included.
    pub fn new(parameter: Parameter, n: usize) -> Result<Self, LandscapeError> {
        if n == 0 || n > MAX_RESOLUTION {
            return Err(LandscapeError::Resolution { found: n });
        }
        let (lo, hi) = parameter.range;
        let values = match n {
            1 => vec![0.5 * (lo + hi)],
            _ => (0..n).map(|k| if k + 1 == n { hi } else { lo + (hi - lo) * k as f64 / (n - 1) as f64 }).collect(),
        };
        Ok(Axis { parameter, values })
    }
}

/// One scored grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The (robust, under `design.robust`) objective of the point's layout; may be infinite
    /// (`condition` of a rank-deficient K, a failed solve).
    pub objective: f64,
    /// What the search minimises there ([`crate::design::Evaluation::cost`]).
    pub cost: f64,
    /// Every constraint holds ([`crate::design::Evaluation::feasible`]).
    pub feasible: bool,
    /// The first constraint the nominal layout violates (`None` when feasible, or when only
    /// the tolerance box of `design.robust` is infeasible).
    pub violated: Option<Constraint>,
}

/// Scores one parameter vector.
fn cell(design: &Design, params: &[f64]) -> Cell {
    let e = design.evaluate(params);
    let violated = if e.feasible() {
        None
    } else {
        design.violations(&e.layout, e.summary.as_ref()).first().map(|v| v.constraint())
    };
    Cell { objective: e.robust_objective.unwrap_or(e.objective), cost: e.cost(), feasible: e.feasible(), violated }
}

/// The design's objective over a grid of two free parameters (docs/models.md, "Landscape
/// maps").
#[derive(Debug, Clone, PartialEq)]
pub struct Map {
    /// Across (columns).
    pub x: Axis,
    /// Up (rows).
    pub y: Axis,
    /// The full parameter vector (radians) the grid passes through: the held values of the
    /// other free parameters.
    pub through: Vec<f64>,
    /// `cells[j][i]`: the point at `y.values[j]`, `x.values[i]`.
    pub cells: Vec<Vec<Cell>>,
}

/// A grid cell: column `i` (x), row `j` (y).
pub type Index = (usize, usize);

impl Map {
    /// Scores the `n` × `n` grid over parameters `x` and `y` (indices into
    /// [`Design::bounds`]), the others at `through`; `row_done` is called after each row.
    pub fn new(
        design: &Design,
        through: &[f64],
        x: usize,
        y: usize,
        n: usize,
        row_done: &(dyn Fn() + Sync),
    ) -> Result<Self, LandscapeError> {
        let list = parameters(design);
        if x == y {
            return Err(LandscapeError::SameAxes { name: list[x].name.clone() });
        }
        let (x, y) = (Axis::new(list[x].clone(), n)?, Axis::new(list[y].clone(), n)?);
        let through = design.clamped(through);
        let cells = y
            .values
            .par_iter()
            .map(|&vy| {
                let mut params = through.clone();
                params[y.parameter.index] = vy;
                let row = x
                    .values
                    .iter()
                    .map(|&vx| {
                        params[x.parameter.index] = vx;
                        cell(design, &params)
                    })
                    .collect();
                row_done();
                row
            })
            .collect();
        Ok(Map { x, y, through, cells })
    }

    /// The parameter vector of cell (i, j).
    pub fn params(&self, (i, j): Index) -> Vec<f64> {
        let mut p = self.through.clone();
        p[self.x.parameter.index] = self.x.values[i];
        p[self.y.parameter.index] = self.y.values[j];
        p
    }

    /// The cell (i, j).
    pub fn at(&self, (i, j): Index) -> &Cell {
        &self.cells[j][i]
    }

    /// The feasible cell of least cost, if any.
    pub fn best(&self) -> Option<Index> {
        self.indices().filter(|&k| self.at(k).feasible).min_by(|&a, &b| self.at(a).cost.total_cmp(&self.at(b).cost))
    }

    /// Up to `count` feasible local minima besides [`Map::best`], lowest first: cells whose
    /// cost is at most every neighbour's (of 8) and below at least one of them.
    pub fn runners_up(&self, count: usize) -> Vec<Index> {
        let best = self.best();
        let mut minima: Vec<Index> =
            self.indices().filter(|&k| Some(k) != best && self.at(k).feasible && self.is_local_minimum(k)).collect();
        minima.sort_by(|&a, &b| self.at(a).cost.total_cmp(&self.at(b).cost));
        minima.truncate(count);
        minima
    }

    fn is_local_minimum(&self, (i, j): Index) -> bool {
        let c = self.at((i, j)).cost;
        let (nx, ny) = (self.x.values.len() as isize, self.y.values.len() as isize);
        let mut lower = false;
        for (di, dj) in [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)] {
            let (a, b) = (i as isize + di, j as isize + dj);
            if a < 0 || b < 0 || a >= nx || b >= ny {
                continue;
            }
            let other = self.at((a as usize, b as usize)).cost;
            if other < c {
                return false;
            }
            lower |= c < other;
        }
        lower
    }

    /// Every cell index, row by row.
    pub fn indices(&self) -> impl Iterator<Item = Index> + '_ {
        let nx = self.x.values.len();
        (0..self.y.values.len()).flat_map(move |j| (0..nx).map(move |i| (i, j)))
    }

    /// The constraints some cell violates, in the order the documentation lists them.
    pub fn violated(&self) -> Vec<Constraint> {
        violated(self.cells.iter().flatten())
    }
}

/// The constraints some of `cells` violate, in the order the documentation lists them.
pub fn violated<'a>(cells: impl Iterator<Item = &'a Cell>) -> Vec<Constraint> {
    let seen: Vec<Constraint> = cells.filter_map(|c| c.violated).collect();
    Constraint::TABLE.iter().map(|(c, _)| *c).filter(|c| seen.contains(c)).collect()
}

/// The design's objective along one free parameter, the others at `through`.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// The parameter and its values.
    pub axis: Axis,
    /// The held parameter vector (radians).
    pub through: Vec<f64>,
    /// One cell per value.
    pub cells: Vec<Cell>,
}

impl Slice {
    /// Scores `n` values of parameter `index` (into [`Design::bounds`]), the others at `through`.
    pub fn new(design: &Design, through: &[f64], index: usize, n: usize) -> Result<Self, LandscapeError> {
        let axis = Axis::new(parameters(design)[index].clone(), n)?;
        let through = design.clamped(through);
        let cells = axis
            .values
            .par_iter()
            .map(|&v| {
                let mut params = through.clone();
                params[index] = v;
                cell(design, &params)
            })
            .collect();
        Ok(Slice { axis, through, cells })
    }
}

/// The design with every free range narrowed to `fraction` of its width on either side of
/// `params` (radians, within the original range): a search of it is a search from there
/// (the explorer's "optimise from here").
pub fn around(design: &Design, params: &[f64], fraction: f64) -> Design {
    let mut next = design.clamped(params).into_iter();
    let mut narrow = |a: &mut Angle| {
        if let Angle::Free(lo, hi) = *a {
            let x = next.next().unwrap_or(lo);
            let w = fraction * (hi - lo);
            *a = Angle::Free((x - w).max(lo), (x + w).min(hi));
        }
    };
    let mut each = |t: &mut RollerTemplate| {
        narrow(&mut t.azimuth);
        narrow(&mut t.elevation);
        narrow(&mut t.tilt);
    };
    let mut out = design.clone();
    match &mut out.template {
        Template::Symmetric { first, .. } => each(first),
        Template::Rollers(list) => list.iter_mut().for_each(each),
    }
    out
}

/// The range (radians) of each angle of a layout when the explorer frees it: azimuth
/// [−180°, 360°] (either convention of the files), elevation and tilt [−90°, 90°].
pub const FREE_RANGES: [(f64, f64); 3] = [
    (-std::f64::consts::PI, 2.0 * std::f64::consts::PI),
    (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
    (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
];

/// A layout seen as a design whose every contact angle is free within [`FREE_RANGES`]
/// (no constraint, the peak slip ratio as objective), and the parameter vector of the layout
/// itself: how the explorer and `map` treat a layout file.
pub fn free_layout(layout: &Layout, commands: &CommandSet, model: Model) -> (Design, Vec<f64>) {
    let free = |r: (f64, f64)| Angle::Free(r.0, r.1);
    let template = layout
        .rollers
        .iter()
        .map(|r| RollerTemplate {
            azimuth: free(FREE_RANGES[0]),
            elevation: free(FREE_RANGES[1]),
            tilt: free(FREE_RANGES[2]),
            kind: r.kind,
            weight: r.weight,
        })
        .collect();
    let design = Design {
        radius: layout.radius,
        template: Template::Rollers(template),
        constraints: Constraints::default(),
        objective: Objective::PeakSlip,
        solver: SolverSettings::default(),
        commands: commands.clone(),
        model,
        robust: None,
    };
    let params = layout.rollers.iter().flat_map(|r| [r.azimuth, r.elevation, r.tilt]).collect();
    (design, params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Roller;

    fn holder() -> Design {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.0));
        free_layout(&layout, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 36), Model::default()).0
    }

    #[test]
    fn axes_span_the_range_with_both_ends() {
        let p = parameters(&holder())[1].clone();
        let axis = Axis::new(p.clone(), 5).unwrap();
        assert_eq!(axis.values.first(), Some(&p.range.0));
        assert_eq!(axis.values.last(), Some(&p.range.1));
        assert!(axis.values.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(Axis::new(p.clone(), 0), Err(LandscapeError::Resolution { found: 0 }));
        assert_eq!(Axis::new(p, MAX_RESOLUTION + 1), Err(LandscapeError::Resolution { found: MAX_RESOLUTION + 1 }));
    }

    /// A free layout's own parameters give back the layout.
    #[test]
    fn a_free_layout_reproduces_its_layout() {
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 30f64.to_radians(), 0.2));
        let (design, params) = free_layout(&layout, &CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 4), Model::default());
        assert_eq!(design.layout(&params).rollers, layout.rollers);
    }
}
