//! MuJoCo MJCF export of a layout driven at one command (docs/physics.md): the sphere on a ball joint
//! at the origin (no gravity); each roller a capsule of radius ρ whose surface touches the
//! sphere at q_i with its axis along η_i, on a slide joint along −q̂_i pressed by a constant
//! force N_i, spinning on a hinge about η_i driven by a velocity actuator at v_i / ρ (the
//! roller surface then moves at v_i e_i, since η × (−ρ q̂) = ρ e).
//!
//! Regimes: `dry` (elliptic cones, impratio 1000, 50 noslip iterations: MuJoCo then comes close
//! to Coulomb friction) and `viscous` (MuJoCo's default contacts, which act as equal viscous
//! dampers below the friction limit: least squares). Stiffer contacts (solref below 0.002)
//! made the pressed rollers chatter off the sphere in our runs, so both keep MuJoCo's default
//! contact softness (docs/physics.md).

use std::fmt::Write as _;

use nalgebra::Vector3;

use crate::geometry::Layout;
use crate::names::{Keyword, keywords};
use crate::report::svg::esc;

keywords! {
    /// Contact settings of the exported model.
    pub enum Regime {
        /// Hard contacts with dry friction (Coulomb).
        Dry => "dry",
        /// MuJoCo's default soft contacts (least squares).
        Viscous => "viscous",
    }
}

/// Physical settings of the export.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MjcfSettings {
    /// Contact regime.
    pub regime: Regime,
    /// Normal preload per unit weight (N): roller i is pressed with N_i = c_i · this / μ.
    pub preload: f64,
    /// Friction coefficient μ of every contact.
    pub friction: f64,
    /// Roller radius ρ as a fraction of the sphere radius.
    pub roller_radius: f64,
}

impl Default for MjcfSettings {
    fn default() -> Self {
        MjcfSettings { regime: Regime::Dry, preload: 10.0, friction: 1.0, roller_radius: 0.25 }
    }
}

/// Why a layout cannot be exported.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ExportError {
    /// An omniwheel: MuJoCo's capsule contact cannot have friction in one direction only.
    #[error(
        "contact {0} is an omniwheel: MuJoCo's sphere-capsule contact has isotropic friction in a frame not aligned with the capsule, so an omniwheel cannot be modelled honestly; export layouts of rollers and supports"
    )]
    Omniwheel(usize),
    /// Not one roller speed per contact.
    #[error("{given} roller speeds for {contacts} contacts")]
    SpeedCount { given: usize, contacts: usize },
}

/// Where roller i sits: capsule centre c = (r + ρ) q̂ and its axis η (unit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollerPlacement {
    /// Capsule centre (m).
    pub center: Vector3<f64>,
    /// Capsule axis η_i.
    pub axis: Vector3<f64>,
    /// Capsule radius ρ (m).
    pub radius: f64,
    /// Half length of the capsule's cylinder (m).
    pub half_length: f64,
}

/// The capsule that touches the sphere at q_i with its axis along η_i.
pub fn placement(layout: &Layout, i: usize, settings: &MjcfSettings) -> RollerPlacement {
    let f = layout.rollers[i].frame();
    let rho = settings.roller_radius * layout.radius;
    RollerPlacement { center: f.normal * (layout.radius + rho), axis: f.axis, radius: rho, half_length: 1.2 * rho }
}

fn v3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

/// The MJCF document for `layout` driven at roller speeds `speeds` (m/s, one per contact).
/// Omniwheels are refused: MuJoCo's sphere-capsule contact frame is not aligned with the
/// capsule axis, so their one-directional friction cannot be modelled by a capsule.
pub fn export(name: &str, layout: &Layout, speeds: &[f64], settings: &MjcfSettings) -> Result<String, ExportError> {
    if let Some(i) = layout.rollers.iter().position(|r| r.kind.carries_drive() && !r.kind.carries_lateral()) {
        return Err(ExportError::Omniwheel(i + 1));
    }
    if speeds.len() != layout.len() {
        return Err(ExportError::SpeedCount { given: speeds.len(), contacts: layout.len() });
    }
    let r = layout.radius;
    let mu = settings.friction;
    let mut out = String::new();
    let _ = writeln!(out, "<mujoco model=\"{}\">", esc(&format!("spheredrive: {name}")));
    let _ = writeln!(
        out,
        "  <!-- spheredrive export, regime {}: sphere r = {r} m at the origin -->",
        settings.regime.name()
    );
    let _ = writeln!(out, "  <compiler angle=\"radian\"/>");
    match settings.regime {
        Regime::Dry => {
            let _ = writeln!(
                out,
                "  <option gravity=\"0 0 0\" timestep=\"0.0002\" integrator=\"implicitfast\" cone=\"elliptic\" impratio=\"1000\" noslip_iterations=\"50\"/>"
            );
            let _ = writeln!(out, "  <default><geom condim=\"3\" friction=\"{mu} 0 0\"/></default>");
        }
        Regime::Viscous => {
            let _ = writeln!(out, "  <option gravity=\"0 0 0\" timestep=\"0.0002\" integrator=\"implicitfast\"/>");
            let _ = writeln!(out, "  <default><geom condim=\"3\" friction=\"{mu} 0 0\"/></default>");
        }
    }
    out.push_str("  <worldbody>\n");
    let _ = writeln!(out, "    <body name=\"sphere\" pos=\"0 0 0\">");
    let _ = writeln!(out, "      <joint name=\"sphere_ball\" type=\"ball\"/>");
    let _ = writeln!(out, "      <geom name=\"sphere\" type=\"sphere\" size=\"{r}\" density=\"100\"/>");
    out.push_str("    </body>\n");
    let mut actuators = String::new();
    let mut ctrl = Vec::new();
    let mut qvel = vec![0.0; 3];
    for (i, roller) in layout.rollers.iter().enumerate() {
        let n = i + 1;
        if !roller.kind.carries_drive() || roller.weight == 0.0 {
            let _ = writeln!(
                out,
                "    <!-- contact {n}: {} without friction, omitted (it does not change ω) -->",
                roller.kind.name()
            );
            continue;
        }
        let p = placement(layout, i, settings);
        let normal = roller.frame().normal;
        let (a, b) = (p.center - p.axis * p.half_length, p.center + p.axis * p.half_length);
        let _ = writeln!(out, "    <body name=\"roller{n}_carriage\" pos=\"0 0 0\">");
        let _ = writeln!(
            out,
            "      <joint name=\"roller{n}_press\" type=\"slide\" axis=\"{}\" damping=\"1\"/>",
            v3(&-normal)
        );
        let _ =
            writeln!(out, "      <inertial pos=\"{}\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>", v3(&p.center));
        let _ = writeln!(out, "      <body name=\"roller{n}_wheel\" pos=\"0 0 0\">");
        // A heavy rotor (armature) starts at v_i/ρ and barely slows under friction; the servo
        // makes up the rest. Stiff servos on light rollers make MuJoCo kick the rollers away.
        let _ = writeln!(
            out,
            "        <joint name=\"roller{n}_spin\" type=\"hinge\" pos=\"{}\" axis=\"{}\" armature=\"1\"/>",
            v3(&p.center),
            v3(&p.axis)
        );
        let _ = writeln!(
            out,
            "        <geom name=\"roller{n}\" type=\"capsule\" fromto=\"{} {}\" size=\"{}\" density=\"500\"/>",
            v3(&a),
            v3(&b),
            p.radius
        );
        out.push_str("      </body>\n    </body>\n");
        let force = roller.weight * settings.preload / mu;
        let _ = writeln!(
            actuators,
            "    <motor name=\"roller{n}_preload\" joint=\"roller{n}_press\" gear=\"1\" ctrlrange=\"0 {force}\"/>"
        );
        let _ = writeln!(actuators, "    <velocity name=\"roller{n}_drive\" joint=\"roller{n}_spin\" kv=\"5\"/>");
        ctrl.push(force);
        ctrl.push(speeds[i] / p.radius);
        qvel.extend([0.0, speeds[i] / p.radius]);
    }
    out.push_str("  </worldbody>\n  <actuator>\n");
    out.push_str(&actuators);
    out.push_str("  </actuator>\n");
    let list = |x: &[f64]| x.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(" ");
    let _ = writeln!(
        out,
        "  <keyframe><key name=\"command\" qvel=\"{}\" ctrl=\"{}\"/></keyframe>",
        list(&qvel),
        list(&ctrl)
    );
    out.push_str("</mujoco>\n");
    Ok(out)
}
