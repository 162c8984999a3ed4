//! Command sets and drive policies (DESIGN §3): what the machine must do, and the roller
//! speeds that are asked of it.

use nalgebra::{Vector2, Vector3};

use crate::kinematics::Kinematics;

/// One wanted motion: travel velocity V_d on the floor and spin ω_z about the vertical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WantedMotion {
    /// Wanted heading φ in degrees, [0, 360).
    pub heading: f64,
    /// V_d = |V| (cos φ, sin φ) in m/s.
    pub velocity: Vector2<f64>,
    /// Spin ω_z in rad/s.
    pub spin: f64,
}

impl WantedMotion {
    /// Travel at `speed` m/s towards `heading` degrees with spin `spin` rad/s.
    pub fn new(speed: f64, heading: f64, spin: f64) -> Self {
        let (s, c) = heading.to_radians().sin_cos();
        WantedMotion {
            heading: heading.rem_euclid(360.0),
            velocity: Vector2::new(c, s) * speed,
            spin,
        }
    }

    /// Commanded travel speed |V_d|.
    pub fn speed(&self) -> f64 {
        self.velocity.norm()
    }

    /// ω_d = (1/r)(−V_y, V_x, r ω_z) (DESIGN §3; the inverse of paper eq. 16).
    #[inline]
    pub fn omega(&self, radius: f64) -> Vector3<f64> {
        let inv = 1.0 / radius;
        Vector3::new(-self.velocity.y * inv, self.velocity.x * inv, self.spin)
    }
}

/// What the machine must do: wanted motions, or explicit roller speeds as in the paper.
#[derive(Debug, Clone, PartialEq)]
pub enum CommandSet {
    /// Wanted motions, turned into roller speeds by a [`DrivePolicy`].
    Motions(Vec<WantedMotion>),
    /// Explicit roller speeds (m/s), one row of N per command.
    RollerSpeeds { rollers: usize, speeds: Vec<f64> },
}

impl CommandSet {
    /// An even heading sweep: `count` headings from `from` (included) to `to` (excluded), degrees.
    pub fn sweep(speed: f64, spin: f64, from: f64, to: f64, count: usize) -> Self {
        let step = (to - from) / count as f64;
        CommandSet::Motions(
            (0..count)
                .map(|k| WantedMotion::new(speed, from + step * k as f64, spin))
                .collect(),
        )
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
}

impl DrivePolicy {
    /// The name used in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            DrivePolicy::Tangent => "tangent",
        }
    }

    /// Writes the roller speeds for the wanted ω_d into `out` (length N).
    #[inline]
    pub fn speeds(self, kin: &Kinematics, omega_d: &Vector3<f64>, out: &mut [f64]) {
        match self {
            DrivePolicy::Tangent => {
                let r = kin.radius();
                for (v, c) in out.iter_mut().zip(kin.contacts()) {
                    *v = if c.kind.is_driven() {
                        -r * c.frame.axis.dot(omega_d)
                    } else {
                        0.0
                    };
                }
            }
        }
    }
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
            let mut v = [0.0; 3];
            DrivePolicy::Tangent.speeds(&kin, &m.omega(0.1), &mut v);
            let p = f64::to_radians(phi);
            let want = [
                (p + 240f64.to_radians()).sin(),
                (p + 120f64.to_radians()).sin(),
                p.sin(),
            ];
            for (a, b) in v.iter().zip(want) {
                assert!((a - b).abs() < 1e-12, "{phi}: {v:?} vs {want:?}");
            }
        }
    }
}
