//! Command sets and drive policies (DESIGN §3): what the machine must do, and the roller
//! speeds that are asked of it.

use nalgebra::{Matrix3, Vector2, Vector3};

use crate::contact::ContactKind;

use crate::kinematics::{Contact, Kinematics, pseudo_inverse};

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
        let heading = crate::simulation::degrees_in_circle(heading);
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

    /// ω_d = (1/r)(−V_y, V_x, r ω_z) (DESIGN §3; the inverse of paper eq. 16).
    #[inline]
    pub fn omega(&self, radius: f64) -> Vector3<f64> {
        let s = self.speed / radius;
        Vector3::new(-self.direction.y * s, self.direction.x * s, self.spin)
    }
}

/// Wanted motions, with the same data also laid out column-wise for fast sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct Motions {
    list: Vec<WantedMotion>,
    batch: MotionBatch,
    /// `spin: free`: each layout picks the spin that minimises its slip (exact drive).
    pub free_spin: bool,
    /// `headings: all`: the list samples the circle, and the peak slip is taken over every
    /// heading exactly where the model allows (DESIGN §5).
    pub all_headings: bool,
}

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
        let batch = MotionBatch {
            a: col(|m| -m.velocity().y),
            b: col(|m| m.velocity().x),
            spin: col(|m| m.spin),
            inverse_speed: col(|m| m.inverse_speed()),
            dir_x: col(|m| m.direction.x),
            dir_y: col(|m| m.direction.y),
        };
        Motions { list, batch, free_spin: false, all_headings: false }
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
    /// Wanted motions, turned into roller speeds by a [`DrivePolicy`].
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
        let step = (to - from) / count as f64;
        Self::motions((0..count).map(|k| WantedMotion::new(speed, from + step * k as f64, spin)).collect())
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

/// How a wanted motion becomes roller speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrivePolicy {
    /// v_i = −r⟨η_i, ω_d⟩: cancels drive slip if the sphere did turn at ω_d (paper §3 inputs).
    Tangent,
    /// Slip-aware inverse kinematics under least squares: the v with K v = ω_d that minimises
    /// Σ c_i ‖Π_i ζ_i‖². With D = Σ c_i η_i η_iᵀ (driven contacts) and E = Σ c_i e_i e_iᵀ
    /// (rollers), v_i = −r⟨η_i, (I + D⁺E) ω_d⟩ (DESIGN §3; the paper's future work).
    Exact,
}

impl DrivePolicy {
    /// The name used in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            DrivePolicy::Tangent => "tangent",
            DrivePolicy::Exact => "exact",
        }
    }

    /// The rows h_i of the linear policy v = H ω_d: `tangent` has h_i = −r η_i, `exact`
    /// h_i = −r (I + E D⁺) η_i; 0 for supports, which have no drive.
    pub fn speed_rows(self, kin: &Kinematics) -> Vec<Vector3<f64>> {
        let r = kin.radius();
        let correction = match self {
            DrivePolicy::Tangent => Matrix3::zeros(),
            DrivePolicy::Exact => exact_correction(kin),
        };
        let row = |c: &Contact| match c.kind {
            ContactKind::Support => Vector3::zeros(),
            _ if c.weight == 0.0 => -c.frame.axis * r,
            _ => -(c.frame.axis + correction * c.frame.axis) * r,
        };
        kin.contacts().iter().map(row).collect()
    }
}

/// The `tangent` speeds v_i = −r⟨η_i, ω_d⟩ for one rotation (0 for supports).
pub fn tangent_speeds(kin: &Kinematics, omega_d: &Vector3<f64>) -> Vec<f64> {
    DrivePolicy::Tangent.speed_rows(kin).iter().map(|h| h.dot(omega_d)).collect()
}

/// E D⁺ (symmetric factors, so (D⁺E)ᵀ): the change of the tangent speeds that makes the
/// drive torques balance the lateral friction of the rollers at ω = ω_d.
fn exact_correction(kin: &Kinematics) -> Matrix3<f64> {
    let (mut d, mut e) = (Matrix3::zeros(), Matrix3::zeros());
    for c in kin.contacts() {
        let (eta, s) = (&c.frame.axis, &c.frame.surface);
        match c.kind {
            ContactKind::Roller => {
                d += eta * eta.transpose() * c.weight;
                e += s * s.transpose() * c.weight;
            }
            ContactKind::Omni => d += eta * eta.transpose() * c.weight,
            ContactKind::Support => {}
        }
    }
    e * pseudo_inverse(&d).0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Layout, Roller};

    #[test]
    fn tangent_policy_gives_the_papers_inputs() {
        // Paper §3: v1 = sin(φ+240°), v2 = sin(φ+120°), v3 = sin φ for ‖V‖ = 1 m/s, ψ = 0.
        let layout = Layout::symmetric(0.1, 3, Roller::new(30f64.to_radians(), 0.3, 0.0));
        let kin = Kinematics::new(&layout);
        for phi in [0.0, 17.0, 123.0, 300.0] {
            let m = WantedMotion::new(1.0, phi, 0.0);
            let rows = DrivePolicy::Tangent.speed_rows(&kin);
            let v: Vec<f64> = rows.iter().map(|h| h.dot(&m.omega(0.1))).collect();
            let p = f64::to_radians(phi);
            let want = [(p + 240f64.to_radians()).sin(), (p + 120f64.to_radians()).sin(), p.sin()];
            for (a, b) in v.iter().zip(want) {
                assert!((a - b).abs() < 1e-12, "{phi}: {v:?} vs {want:?}");
            }
        }
    }
}
