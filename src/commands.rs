//! Command sets (docs/models.md, "Drive policies"): what the machine must do, as wanted
//! motions or as explicit roller speeds. Independent of any layout.

use nalgebra::{Vector2, Vector3};

use crate::geometry::degrees_in_circle;

/// One wanted motion: travel at |V_d| towards heading φ on the floor, spin ω_z about the vertical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WantedMotion {
    /// Wanted heading φ in degrees, [0, 360).
    pub heading: f64,
    /// Commanded travel speed |V_d| (m/s, ≥ 0).
    pub speed: f64,
    /// (cos φ, sin φ).
    pub direction: Vector2<f64>,
    /// Spin ω_z in rad/s.
    pub spin: f64,
}

impl WantedMotion {
    /// Travel at `speed` m/s towards `heading` degrees with spin `spin` rad/s.
    pub fn new(speed: f64, heading: f64, spin: f64) -> Self {
        let (s, c) = heading.to_radians().sin_cos();
        let heading = degrees_in_circle(heading);
        WantedMotion { heading, speed, direction: Vector2::new(c, s), spin }
    }

    /// V_d = |V_d| (cos φ, sin φ) in m/s.
    #[inline]
    pub fn velocity(&self) -> Vector2<f64> {
        self.direction * self.speed
    }

    /// 1 / |V_d|, or 0 for a command without travel (its slip ratio is undefined).
    #[inline]
    pub fn inverse_speed(&self) -> f64 {
        if self.speed > 0.0 { 1.0 / self.speed } else { 0.0 }
    }

    /// ω_d = (1/r)(−V_y, V_x, r ω_z) (docs/conventions.md; the inverse of paper eq. 16).
    #[inline]
    pub fn omega(&self, radius: f64) -> Vector3<f64> {
        let s = self.speed / radius;
        Vector3::new(-self.direction.y * s, self.direction.x * s, self.spin)
    }
}

/// How the headings of wanted motions were given (`commands.headings`, docs/problem-files.md).
#[derive(Debug, Clone, PartialEq)]
pub enum Headings {
    /// `{from, to, count}`: `count` headings from `from` (included) to `to` (excluded), degrees.
    Sweep {
        /// First heading (degrees).
        from: f64,
        /// End of the sweep (degrees, excluded).
        to: f64,
        /// Number of headings (≥ 1).
        count: usize,
    },
    /// The headings as listed (degrees, not brought into [0, 360)).
    List(Vec<f64>),
    /// `all`: 360 headings 0°, 1°, …, 359°, and the summary over the whole circle where it applies.
    All,
}

impl Headings {
    /// Number of headings.
    pub fn count(&self) -> usize {
        match self {
            Headings::Sweep { count, .. } => *count,
            Headings::List(list) => list.len(),
            Headings::All => 360,
        }
    }

    /// The headings in degrees, in order.
    pub fn degrees(&self) -> Vec<f64> {
        match self {
            Headings::Sweep { from, to, count } => {
                let step = (to - from) / *count as f64;
                (0..*count).map(|k| from + step * k as f64).collect()
            }
            Headings::List(list) => list.clone(),
            Headings::All => Headings::Sweep { from: 0.0, to: 360.0, count: 360 }.degrees(),
        }
    }

    /// For an N-fold symmetric layout: the first 1/N of headings spaced evenly over the whole
    /// circle (`all`, or a sweep over 360° whose count N divides), which stand for all of them
    /// (turning the layout by 360°/N maps it onto itself and each heading onto the heading
    /// count/N further on). `None` for other heading sets, or N < 2.
    pub fn fundamental(&self, n: usize) -> Option<Headings> {
        let (from, to, count) = match *self {
            Headings::All => (0.0, 360.0, 360),
            Headings::Sweep { from, to, count } => (from, to, count),
            Headings::List(_) => return None,
        };
        let whole = (to - from - 360.0).abs() <= 1e-12 * 360.0;
        (n >= 2 && whole && count.is_multiple_of(n)).then(|| Headings::Sweep {
            from,
            to: from + (to - from) / n as f64,
            count: count / n,
        })
    }
}

/// `commands.spin` (docs/problem-files.md): one spin, a list of spins, or `free`.
#[derive(Debug, Clone, PartialEq)]
pub enum Spin {
    /// `spin: free`: each command gets the spin that slips least.
    Free,
    /// One spin ω_z (rad/s) for every command.
    Fixed(f64),
    /// Spins ω_z (rad/s): every heading at each spin, spin by spin in the order given.
    List(Vec<f64>),
}

impl Spin {
    /// The spins the commands run at, in order; `[0]` under `free` (where they start).
    pub fn values(&self) -> &[f64] {
        match self {
            Spin::Free => &[0.0],
            Spin::Fixed(x) => std::slice::from_ref(x),
            Spin::List(list) => list,
        }
    }
}

/// Wanted motions as a problem file gives them: one speed, the spin (or spins, or `free`) and
/// the headings; kept with the motions so that a result can name the commands it ran.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionSpec {
    /// |V_d| (m/s).
    pub speed: f64,
    /// ω_z.
    pub spin: Spin,
    /// The headings.
    pub headings: Headings,
}

/// Wanted motions, with the same data also laid out column-wise for fast sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    list: Vec<WantedMotion>,
    batch: Box<MotionBatch>,
    spec: Option<MotionSpec>,
    /// `spin: free`: each layout picks the spin that minimises its slip (exact drive).
    pub free_spin: bool,
    /// `headings: all`: the list samples the circle, and the summary is taken over every
    /// heading exactly where the model allows (docs/models.md, "Every heading at once").
    pub all_headings: bool,
    /// The one travel speed of every command, if they share one.
    speed: Option<f64>,
    /// The distinct spins in order of first appearance, with the number of commands at each
    /// (empty beyond [`CIRCLE_SPINS`] distinct spins).
    spins: Vec<(f64, usize)>,
}

/// Most distinct spins [`Motions::circle`] tells apart.
pub const CIRCLE_SPINS: usize = 64;

/// Wanted motions column by column: ω_d = (a/r, b/r, spin) with (a, b) = (−V_y, V_x), and
/// 1/|V_d| and the unit heading (cos φ, sin φ). Independent of the layout; built once.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MotionBatch {
    /// −V_y (m/s).
    pub a: Vec<f64>,
    /// V_x (m/s).
    pub b: Vec<f64>,
    /// ω_z (rad/s).
    pub spin: Vec<f64>,
    /// 1 / |V_d|, 0 where the command does not travel.
    pub inverse_speed: Vec<f64>,
    /// cos φ.
    pub dir_x: Vec<f64>,
    /// sin φ.
    pub dir_y: Vec<f64>,
}

impl Motions {
    /// Wraps a list of wanted motions.
    pub fn new(list: Vec<WantedMotion>) -> Self {
        let col = |f: fn(&WantedMotion) -> f64| list.iter().map(f).collect::<Vec<f64>>();
        let batch = Box::new(MotionBatch {
            a: col(|m| -m.velocity().y),
            b: col(|m| m.velocity().x),
            spin: col(|m| m.spin),
            inverse_speed: col(|m| m.inverse_speed()),
            dir_x: col(|m| m.direction.x),
            dir_y: col(|m| m.direction.y),
        });
        let speed = list.first().map(|m| m.speed).filter(|&v| list.iter().all(|m| m.speed == v));
        let mut spins: Vec<(f64, usize)> = Vec::new();
        for m in &list {
            if let Some((_, n)) = spins.iter_mut().find(|(w, _)| *w == m.spin) {
                *n += 1;
            } else if spins.len() < CIRCLE_SPINS {
                spins.push((m.spin, 1));
            } else {
                spins.clear();
                break;
            }
        }
        Motions { list, batch, spec: None, free_spin: false, all_headings: false, speed, spins }
    }

    /// Under `headings: all`, when every command travels at one speed |V| and the spins are
    /// few: |V| and each spin Ω with the number of commands at it, so that the commands at Ω
    /// stand for u(φ) = (cos φ, sin φ) over the whole circle (docs/models.md, "Every heading at
    /// once"); `None` otherwise.
    pub fn circle(&self) -> Option<(f64, &[(f64, usize)])> {
        let speed = self.speed.filter(|_| self.all_headings && !self.spins.is_empty())?;
        Some((speed, &self.spins))
    }

    /// [`Motions::circle`] with the circles to evaluate: under `spin: free` the spin asked for
    /// does not count (P z = 0), so one circle (spin 0, weight 1) stands for all.
    pub fn circle_spins(&self) -> Option<(f64, &[(f64, usize)])> {
        const FREE: &[(f64, usize)] = &[(0.0, 1)];
        let (speed, spins) = self.circle()?;
        Some((speed, if self.free_spin { FREE } else { spins }))
    }

    /// The motions of a problem file's `commands:`: every heading at the first spin, then every
    /// heading at the next (free spin starts at spin 0).
    pub fn from_spec(spec: MotionSpec) -> Self {
        let degrees = spec.headings.degrees();
        let list = spec
            .spin
            .values()
            .iter()
            .flat_map(|&spin| degrees.iter().map(move |&h| WantedMotion::new(spec.speed, h, spin)))
            .collect();
        let mut motions = Motions::new(list);
        motions.free_spin = spec.spin == Spin::Free;
        motions.all_headings = spec.headings == Headings::All;
        motions.spec = Some(spec);
        motions
    }

    /// How the motions were given, when they came from one speed, spin and heading set (with
    /// `free_spin` and `all_headings` as they are now).
    pub fn spec(&self) -> Option<MotionSpec> {
        let given = self.spec.as_ref()?;
        let spin = match (&given.spin, self.free_spin) {
            (_, true) => Spin::Free,
            (Spin::Free, false) => Spin::Fixed(0.0),
            (spin, false) => spin.clone(),
        };
        let headings = match (&given.headings, self.all_headings) {
            (_, true) => Headings::All,
            (Headings::All, false) => Headings::Sweep { from: 0.0, to: 360.0, count: 360 },
            (h, false) => h.clone(),
        };
        Some(MotionSpec { speed: given.speed, spin, headings })
    }

    /// The column-wise data.
    pub fn batch(&self) -> &MotionBatch {
        &self.batch
    }
}

impl std::ops::Deref for Motions {
    type Target = [WantedMotion];
    fn deref(&self) -> &[WantedMotion] {
        &self.list
    }
}

/// What the machine must do: wanted motions, or explicit roller speeds as in the paper.
#[derive(Debug, Clone, PartialEq)]
pub enum CommandSet {
    /// Wanted motions, turned into roller speeds by the model's drive policy.
    Motions(Motions),
    /// Explicit roller speeds (m/s), one row of N per command.
    RollerSpeeds { rollers: usize, speeds: Vec<f64> },
}

impl CommandSet {
    /// Wanted motions in the given order.
    pub fn motions(list: Vec<WantedMotion>) -> Self {
        CommandSet::Motions(Motions::new(list))
    }

    /// An even heading sweep: `count` headings from `from` (included) to `to` (excluded), degrees.
    pub fn sweep(speed: f64, spin: f64, from: f64, to: f64, count: usize) -> Self {
        let headings = Headings::Sweep { from, to, count };
        CommandSet::Motions(Motions::from_spec(MotionSpec { speed, spin: Spin::Fixed(spin), headings }))
    }

    /// Number of commands.
    pub fn len(&self) -> usize {
        match self {
            CommandSet::Motions(m) => m.len(),
            CommandSet::RollerSpeeds { rollers, speeds } => speeds.len() / (*rollers).max(1),
        }
    }

    /// True when there is no command.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fundamental_domain_is_the_first_nth_of_a_whole_circle() {
        let sweep = |from: f64, to: f64, count: usize| Headings::Sweep { from, to, count };
        // Its headings are the first count/N of the whole set's.
        for (whole, n) in [(Headings::All, 3), (sweep(10.0, 370.0, 72), 4), (sweep(-90.0, 270.0, 90), 5)] {
            let part = whole.fundamental(n).unwrap();
            let (all, first) = (whole.degrees(), part.degrees());
            assert_eq!(first.len() * n, all.len());
            for (a, b) in first.iter().zip(&all) {
                assert!((a - b).abs() < 1e-12, "{whole:?} / {n}: {a} vs {b}");
            }
        }
        // Not a whole circle, a count N does not divide, N < 2, a list, a reversed sweep.
        assert_eq!(sweep(0.0, 180.0, 90).fundamental(3), None);
        assert_eq!(Headings::All.fundamental(7), None);
        assert_eq!(Headings::All.fundamental(1), None);
        assert_eq!(Headings::List(vec![0.0, 120.0, 240.0]).fundamental(3), None);
        assert_eq!(sweep(360.0, 0.0, 360).fundamental(3), None);
    }
}
