//! Exact drive under dry friction (docs/models.md, "Drive policies"): roller speeds v for
//! which the Coulomb equilibrium ω_C(v) = argmin Σ c_i ‖Π_i ζ_i(ω, v)‖ is the wanted ω_d.
//!
//! At ω_d every roller's lateral slip l_i = r⟨e_i, ω_d⟩ is fixed (its speed only moves the
//! drive slip d_i = −r⟨η_i, ω_d⟩ − v_i). ω_d is optimal exactly when there are forces
//! u_i = (a_i, b_i) (drive, lateral) with torque balance Σ (b_i e_i − a_i η_i) = 0 and
//! - a roller with l_i ≠ 0 slides: ‖u_i‖ = c_i, u_i ∥ (d_i, l_i), so sign b_i = sign l_i;
//! - a roller with l_i = 0 may stick (d_i = 0): ‖u_i‖ ≤ c_i;
//! - an omniwheel sticks: |a_i| ≤ c_i (its lateral part carries no friction).
//!
//! A sliding roller then dissipates c_i ‖ζ_i‖ = c_i |l_i| / g_i with g_i = |b_i| / c_i ∈ (0, 1].
//! Relaxing ‖u_i‖ = c_i to ≤ makes the least-power speeds a second-order cone program:
//! minimise Σ c_i |l_i| t_i subject to t_i g_i ≥ 1, ‖u_i‖ ≤ c_i and the balance. If the
//! relaxation is infeasible, no speeds exist (a certificate). If its optimum puts every sliding
//! force on its friction circle, it is the exact least-power answer; otherwise a Newton
//! projection onto the circles finds an exact one, or the command is reported as not found.

use clarabel::solver::{SolverStatus, SupportedConeT};
use nalgebra::{Matrix3, Matrix3xX, Vector3};

use crate::model::socp::solve_linear_cone;
use crate::model::{Hold, Infeasibility, Kinematics};

/// How one contact enters the problem at ω_d.
#[derive(Debug, Clone, Copy)]
enum Role {
    /// No friction (support or zero weight).
    Free,
    /// Omniwheel, sticking: force a e_i with |a| ≤ c.
    Omni,
    /// Roller without lateral slip, sticking: any force in its disc.
    Disc,
    /// Roller with lateral slip l (m/s): slides, force on its friction circle.
    Arc(f64),
}

/// Variable layout of one contact: index of a, b and t in x.
#[derive(Debug, Clone, Copy)]
struct Slot {
    contact: usize,
    role: Role,
    a: usize,
}

/// Lateral slips below this fraction of r‖ω_d‖ count as zero (the roller may stick).
const LATERAL_TOL: f64 = 1e-9;

/// Sliding angles with |β| above this (sin α < 7e-4, drive slip over 1500 times the lateral
/// slip) count as unbounded roller speeds: the balance is only approached, not reached.
const MAX_BETA: f64 = 8.0;

/// Relative offset of the spins tried either side of a roller's sticking spin.
const SIDE: f64 = 1e-7;

/// A sliding force at least this fraction of its friction limit counts as on the circle.
const CIRCLE_TOL: f64 = 1e-7;

/// The least-power roller speeds that hold ω_d under dry friction (see the module text).
pub fn hold(kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<Hold, Infeasibility> {
    let scale = kin.radius() * omega_d.norm();
    if kin.out_of_range(omega_d) {
        return Err(Infeasibility::OutOfRange);
    }
    let slots = slots(kin, omega_d, scale);
    let n = slots.last().map_or(0, |s| s.a + width(s.role));
    if n == 0 || !slots.iter().any(|s| matches!(s.role, Role::Arc(_))) {
        return Ok(finish(kin, omega_d, &slots, &vec![0.0; n], true));
    }
    let x = relaxation(kin, &slots, n)?;
    if on_circles(kin, &slots, &x) {
        return Ok(finish(kin, omega_d, &slots, &x, true));
    }
    let x = project(kin, &slots, &x).ok_or(Infeasibility::NotFound)?;
    Ok(finish(kin, omega_d, &slots, &x, false))
}

/// Number of variables of a role: omni a; disc a, b; arc a, b, t.
fn width(role: Role) -> usize {
    match role {
        Role::Free => 0,
        Role::Omni => 1,
        Role::Disc => 2,
        Role::Arc(_) => 3,
    }
}

fn slots(kin: &Kinematics, omega_d: &Vector3<f64>, scale: f64) -> Vec<Slot> {
    let r = kin.radius();
    let mut next = 0;
    let mut out = Vec::with_capacity(kin.len());
    for (i, c) in kin.contacts().iter().enumerate() {
        let lateral = r * c.frame.surface.dot(omega_d);
        let role = match () {
            _ if !c.is_frictional() => Role::Free,
            _ if !c.has_lateral() => Role::Omni,
            _ if lateral.abs() <= LATERAL_TOL * scale => Role::Disc,
            _ => Role::Arc(lateral),
        };
        out.push(Slot { contact: i, role, a: next });
        next += width(role);
    }
    out
}

/// The SOCP relaxation; x holds a, b, t per slot (b and t scaled: b = c g sign l).
fn relaxation(kin: &Kinematics, slots: &[Slot], n: usize) -> Result<Vec<f64>, Infeasibility> {
    let contacts = kin.contacts();
    let mut columns: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    let mut q = vec![0.0; n];
    // Rows 0..3: balance Σ (b e − a η) = 0 (zero cone).
    for s in slots {
        let f = &contacts[s.contact].frame;
        if width(s.role) >= 1 {
            for (k, x) in f.axis.iter().enumerate() {
                columns[s.a].push((k, -x));
            }
        }
        if width(s.role) >= 2 {
            for (k, x) in f.surface.iter().enumerate() {
                columns[s.a + 1].push((k, *x));
            }
        }
    }
    let mut b = vec![0.0; 3];
    let mut cones = vec![SupportedConeT::ZeroConeT(3)];
    for s in slots {
        let c = contacts[s.contact].weight;
        let row = b.len();
        match s.role {
            Role::Free => continue,
            Role::Omni => {
                columns[s.a].push((row + 1, -1.0));
                b.extend([c, 0.0]);
                cones.push(SupportedConeT::SecondOrderConeT(2));
            }
            Role::Disc | Role::Arc(_) => {
                columns[s.a].push((row + 1, -1.0));
                columns[s.a + 1].push((row + 2, -1.0));
                b.extend([c, 0.0, 0.0]);
                cones.push(SupportedConeT::SecondOrderConeT(3));
            }
        }
        if let Role::Arc(l) = s.role {
            // t g ≥ 1 with g = sign(l) b / c: ‖(2, t − g)‖ ≤ t + g.
            let g = l.signum() / c;
            let row = b.len();
            columns[s.a + 1].push((row, -g));
            columns[s.a + 1].push((row + 2, g));
            columns[s.a + 2].push((row, -1.0));
            columns[s.a + 2].push((row + 2, -1.0));
            b.extend([0.0, 2.0, 0.0]);
            cones.push(SupportedConeT::SecondOrderConeT(3));
            q[s.a + 2] = c * l.abs();
        }
    }
    let sol = solve_linear_cone(&q, &columns, &b, &cones, 200).map_err(|_| Infeasibility::NotFound)?;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(sol.x),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Err(Infeasibility::Unbalanced),
        _ => Err(Infeasibility::NotFound),
    }
}

/// True when every sliding roller's force is on its friction circle.
fn on_circles(kin: &Kinematics, slots: &[Slot], x: &[f64]) -> bool {
    slots.iter().all(|s| match s.role {
        Role::Arc(_) => {
            let c = kin.contacts()[s.contact].weight;
            x[s.a].hypot(x[s.a + 1]) >= c * (1.0 - CIRCLE_TOL)
        }
        _ => true,
    })
}

/// Newton projection onto the friction circles. Each sliding force becomes c (cos θ, sin θ)
/// with θ = sign(l) · 2 atan(e^β), so its lateral part always opposes the slip; the sticking
/// forces stay free. Damped Gauss–Newton (minimum-norm steps) on the balance from the
/// relaxation's angles and from a grid of starts; the converged solution of least power, or
/// `None` when no start converges with every sticking force inside its disc.
fn project(kin: &Kinematics, slots: &[Slot], x: &[f64]) -> Option<Vec<f64>> {
    let arcs: Vec<&Slot> = slots.iter().filter(|s| matches!(s.role, Role::Arc(_))).collect();
    let to_beta = |a: f64, b: f64, l: f64| {
        let alpha = (l.signum() * b).atan2(a).clamp(1e-6, std::f64::consts::PI - 1e-6);
        (alpha / 2.0).tan().ln()
    };
    let start: Vec<f64> = arcs.iter().map(|s| to_beta(x[s.a], x[s.a + 1], lateral(s))).collect();
    let mut starts = vec![start];
    let grid = [-1.5, -0.5, 0.5, 1.5];
    let combos = if arcs.len() <= 3 { grid.len().pow(arcs.len() as u32) } else { 16 };
    for k in 0..combos {
        starts.push((0..arcs.len()).map(|j| grid[(k / 4usize.pow((j % 3) as u32) + j / 3 * k) % 4]).collect());
    }
    let free = free_forces(slots, x);
    let mut found: Vec<Vec<f64>> = starts
        .into_iter()
        .filter_map(|beta| newton(kin, slots, beta, free.clone()))
        .map(|(beta, free)| assemble(kin, slots, &beta, &free))
        .collect();
    found.sort_by(|a, b| power(kin, slots, a).total_cmp(&power(kin, slots, b)));
    // Descend from the three best distinct balances (their local minima may differ).
    found.dedup_by(|a, b| a.iter().zip(b.iter()).all(|(x, y)| (x - y).abs() < 1e-6));
    found
        .iter()
        .take(3)
        .map(|x| {
            let beta: Vec<f64> = arcs.iter().map(|s| to_beta(x[s.a], x[s.a + 1], lateral(s))).collect();
            let (beta, free) = descend(kin, slots, beta, free_forces(slots, x));
            assemble(kin, slots, &beta, &free)
        })
        .min_by(|a, b| power(kin, slots, a).total_cmp(&power(kin, slots, b)))
}

fn lateral(s: &Slot) -> f64 {
    if let Role::Arc(l) = s.role { l } else { 0.0 }
}

/// The sticking forces of x: a per omniwheel, (a, b) per sticking roller.
fn free_forces(slots: &[Slot], x: &[f64]) -> Vec<f64> {
    let mut free = Vec::new();
    for s in slots {
        match s.role {
            Role::Omni => free.push(x[s.a]),
            Role::Disc => free.extend([x[s.a], x[s.a + 1]]),
            _ => {}
        }
    }
    free
}

/// Damped Gauss–Newton on the balance; the converged (β, free) if the sticking forces fit.
fn newton(kin: &Kinematics, slots: &[Slot], mut beta: Vec<f64>, mut free: Vec<f64>) -> Option<(Vec<f64>, Vec<f64>)> {
    let force_scale: f64 = kin.contacts().iter().map(|c| c.weight).sum();
    let mut damping = 1e-6 * force_scale * force_scale;
    let (mut res, mut jac) = balance(kin, slots, &beta, &free);
    for _ in 0..100 {
        if res.norm() <= 1e-12 * force_scale {
            break;
        }
        let jjt = &jac * jac.transpose() + Matrix3::identity() * damping;
        let y = jjt.try_inverse()? * res;
        let (mut b2, mut f2) = (beta.clone(), free.clone());
        for (k, v) in b2.iter_mut().chain(f2.iter_mut()).enumerate() {
            *v -= jac.column(k).dot(&y);
        }
        if b2.iter().any(|b| b.abs() > 2.0 * MAX_BETA) {
            return None; // heading for an unbounded drive slip
        }
        let (r2, j2) = balance(kin, slots, &b2, &f2);
        if r2.norm() < res.norm() {
            (beta, free, res, jac) = (b2, f2, r2, j2);
            damping = (damping * 0.1).max(1e-15 * force_scale * force_scale);
        } else if damping > 1e8 * force_scale * force_scale {
            break; // stalled away from a balance
        } else {
            damping *= 10.0;
        }
    }
    let finite = beta.iter().all(|b| b.abs() <= MAX_BETA);
    let fits = sticking_fits(kin, slots, &free);
    (res.norm() <= 1e-10 * force_scale && finite && fits).then_some((beta, free))
}

/// Lowers the power P(β) = Σ c_i |l_i| / sin α_i along the balanced solutions: steps down
/// the gradient projected on the null space of the balance Jacobian, each followed by a
/// Newton return to the balance, halving the step until the power drops (at most 60 steps).
fn descend(kin: &Kinematics, slots: &[Slot], mut beta: Vec<f64>, mut free: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    let weights: Vec<f64> = slots
        .iter()
        .filter(|s| matches!(s.role, Role::Arc(_)))
        .map(|s| kin.contacts()[s.contact].weight * lateral(s).abs())
        .collect();
    let power_of =
        |beta: &[f64]| -> f64 { beta.iter().zip(&weights).map(|(b, w)| w / (2.0 * b.exp().atan()).sin()).sum() };
    let mut power = power_of(&beta);
    let mut step = 1.0;
    for _ in 0..60 {
        let (_, jac) = balance(kin, slots, &beta, &free);
        // dP/dβ = −w cot α (α = 2 atan e^β, dα/dβ = sin α); the free forces cost nothing.
        let mut grad = nalgebra::DVector::zeros(jac.ncols());
        for (k, (b, w)) in beta.iter().zip(&weights).enumerate() {
            grad[k] = -w / (2.0 * b.exp().atan()).tan();
        }
        let Some(inv) = (&jac * jac.transpose()).try_inverse() else { break };
        let tangent = &grad - jac.transpose() * (inv * (&jac * &grad));
        if tangent.norm() <= 1e-12 * (1.0 + power) {
            break;
        }
        let trial = loop {
            let b2: Vec<f64> = beta.iter().enumerate().map(|(k, b)| b - step * tangent[k]).collect();
            let f2: Vec<f64> = free.iter().enumerate().map(|(k, f)| f - step * tangent[beta.len() + k]).collect();
            match newton(kin, slots, b2, f2) {
                Some((b, f)) if power_of(&b) < power => break Some((b, f)),
                _ if step < 1e-10 => break None,
                _ => step *= 0.5,
            }
        };
        let Some((b, f)) = trial else { break };
        (beta, free, power) = (b.clone(), f, power_of(&b));
        step *= 2.0;
    }
    (beta, free)
}

/// True when every omniwheel and sticking roller force is within its friction disc.
fn sticking_fits(kin: &Kinematics, slots: &[Slot], free: &[f64]) -> bool {
    let mut k = 0;
    slots.iter().all(|s| {
        let c = kin.contacts()[s.contact].weight * (1.0 + 1e-9);
        match s.role {
            Role::Omni => {
                k += 1;
                free[k - 1].abs() <= c
            }
            Role::Disc => {
                k += 2;
                free[k - 2].hypot(free[k - 1]) <= c
            }
            _ => true,
        }
    })
}

/// The sliding angle θ = sign(l) · 2 atan(e^β) of an arc.
fn angle(beta: f64, l: f64) -> f64 {
    l.signum() * 2.0 * beta.exp().atan()
}

/// x from (β, free), in the relaxation's layout (t unused).
fn assemble(kin: &Kinematics, slots: &[Slot], beta: &[f64], free: &[f64]) -> Vec<f64> {
    let n = slots.last().map_or(0, |s| s.a + width(s.role));
    let mut x = vec![0.0; n];
    let (mut ka, mut kf) = (0, 0);
    for s in slots {
        let c = kin.contacts()[s.contact].weight;
        match s.role {
            Role::Arc(l) => {
                let (sn, cs) = angle(beta[ka], l).sin_cos();
                (x[s.a], x[s.a + 1]) = (c * cs, c * sn);
                ka += 1;
            }
            Role::Omni => {
                x[s.a] = free[kf];
                kf += 1;
            }
            Role::Disc => {
                (x[s.a], x[s.a + 1]) = (free[kf], free[kf + 1]);
                kf += 2;
            }
            Role::Free => {}
        }
    }
    x
}

/// Σ c_i ‖ζ_i‖ = Σ c_i |l_i| · c_i / |b_i| over the sliding rollers of x.
fn power(kin: &Kinematics, slots: &[Slot], x: &[f64]) -> f64 {
    slots
        .iter()
        .map(|s| match s.role {
            Role::Arc(l) => {
                let c = kin.contacts()[s.contact].weight;
                c * l.abs() * x[s.a].hypot(x[s.a + 1]) / x[s.a + 1].abs()
            }
            _ => 0.0,
        })
        .sum()
}

/// Net torque direction Σ (b e − a η) and its Jacobian in (β, free forces).
fn balance(kin: &Kinematics, slots: &[Slot], beta: &[f64], free: &[f64]) -> (Vector3<f64>, Matrix3xX<f64>) {
    let contacts = kin.contacts();
    let mut res = Vector3::zeros();
    let mut jac = Matrix3xX::zeros(beta.len() + free.len());
    let (mut ka, mut kf) = (0, 0);
    let m = beta.len();
    for s in slots {
        let (f, c) = (&contacts[s.contact].frame, contacts[s.contact].weight);
        match s.role {
            Role::Arc(l) => {
                let theta = angle(beta[ka], l);
                let (sn, cs) = theta.sin_cos();
                res += (f.surface * sn - f.axis * cs) * c;
                // α = 2 atan(e^β) has dα/dβ = sin α = |sin θ|.
                let dtheta = l.signum() * sn.abs();
                jac.set_column(ka, &((f.surface * cs + f.axis * sn) * (c * dtheta)));
                ka += 1;
            }
            Role::Omni => {
                res -= f.axis * free[kf];
                jac.set_column(m + kf, &(-f.axis));
                kf += 1;
            }
            Role::Disc => {
                res += f.surface * free[kf + 1] - f.axis * free[kf];
                jac.set_column(m + kf, &(-f.axis));
                jac.set_column(m + kf + 1, &f.surface);
                kf += 2;
            }
            Role::Free => {}
        }
    }
    (res, jac)
}

/// Speeds v_i = −r⟨η_i, ω_d⟩ − d_i with d_i = l_i a_i / b_i for sliding rollers, 0 otherwise,
/// and the power Σ c_i ‖Π_i ζ_i‖ they dissipate at ω_d, taken from every contact's slip (a
/// sticking contact's slip is 0 only to the solver's tolerance).
fn finish(kin: &Kinematics, omega_d: &Vector3<f64>, slots: &[Slot], x: &[f64], least_power: bool) -> Hold {
    let mut speeds = kin.tangent_speeds(omega_d);
    for s in slots {
        if let Role::Arc(l) = s.role {
            speeds[s.contact] -= l * x[s.a] / x[s.a + 1];
        }
    }
    let power = kin.contacts().iter().zip(&speeds).map(|(c, v)| c.weight * c.slip(omega_d, *v).norm()).sum();
    Hold { speeds, power, least_power }
}

/// `spin: free` under dry friction: the spin (rad/s) and speeds of least power for the travel
/// part of ω_d. Feasibility depends only on the signs of the lateral slips l_i(ω_z), which
/// are affine in the spin, and for fixed signs the least power is a minimum of functions
/// linear in |l_i|, so concave in the spin between sign changes: the optimum is at a spin
/// where some roller's lateral slip vanishes (it sticks), or the limit there. Those spins (and
/// either side of them) are tried, or the wanted spin when no lateral slip depends on it.
pub fn hold_free_spin(kin: &Kinematics, omega_d: &Vector3<f64>) -> Result<(f64, Hold), Infeasibility> {
    let mut spins: Vec<f64> = kin
        .contacts()
        .iter()
        .filter(|c| c.has_lateral() && c.weight > 0.0)
        .filter(|c| c.frame.surface.z.abs() > 1e-12)
        .map(|c| -(c.frame.surface.x * omega_d.x + c.frame.surface.y * omega_d.y) / c.frame.surface.z)
        .collect();
    if spins.is_empty() {
        spins.push(omega_d.z);
    }
    // Also just either side of each zero: the optimum may be the limit of a sliding pattern,
    // whose sticking force lies on the edge of its disc, which Newton rarely lands on.
    let sides: Vec<f64> = spins.iter().flat_map(|s| [s - SIDE * (1.0 + s.abs()), s + SIDE * (1.0 + s.abs())]).collect();
    spins.extend(sides);
    let mut best: Result<(f64, Hold), Infeasibility> = Err(Infeasibility::Unbalanced);
    for spin in spins {
        match hold(kin, &Vector3::new(omega_d.x, omega_d.y, spin)) {
            Ok(d) if best.as_ref().is_ok_and(|(_, b)| b.power <= d.power) => {}
            Ok(d) => best = Ok((spin, d)),
            Err(e) if best.is_err() && e != Infeasibility::Unbalanced => best = Err(e),
            Err(_) => {}
        }
    }
    best
}
