//! The summary over every heading: from the per-contact maps (A_i, b_i) and the
//! travel map (B, c), and from the angles (K, the linear response and the summary).
//!
//! `SPHEREDRIVE_BENCH_CLOCK=cpu` measures the benchmark thread's CPU time instead of wall time,
//! for a machine shared with other work (time slices lost to other processes do not count).

use std::hint::black_box;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{Criterion, Throughput, criterion_main};
use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};
use spheredrive::commands::{Headings, MotionSpec, Motions, Spin};
use spheredrive::geometry::frames;
use spheredrive::metrics::continuous::{continuous_summary, response_summary, slip_circle, slip_maps, travel_map};
use spheredrive::model::contacts::contacts_of;
use spheredrive::model::{CircleResponse, LinearResponse};
use spheredrive::simulation::summarize;
use spheredrive::{CommandSet, DrivePolicy, Kinematics, Layout, Model, Roller, SlipModel};

/// Pattern IV (azimuths 30°, 150°, 270°, holding angle 30°) or its 8-roller version, tilted so
/// that the slips are not all alike.
fn layout(n: usize) -> Layout {
    Layout::symmetric(0.1, n, Roller::new(30f64.to_radians(), 30f64.to_radians(), 10f64.to_radians()))
}

type Maps = (Vec<(Matrix3x2<f64>, Vector3<f64>)>, Matrix2<f64>, Vector2<f64>);

fn maps(n: usize, drive: DrivePolicy, spin: f64) -> Maps {
    let kin = Kinematics::new(&layout(n));
    let response = CircleResponse::new(&kin, drive, false);
    let (b, c) = travel_map(&response, 1.0, spin);
    (slip_maps(&response, 1.0, spin).collect(), b, c)
}

fn from_maps<M: Measurement + 'static>(c: &mut Criterion<M>) {
    for (n, drive, spin, name) in [
        (3, DrivePolicy::Exact, 0.0, "continuous summary from the maps, 3 rollers"),
        (8, DrivePolicy::Exact, 0.0, "continuous summary from the maps, 8 rollers"),
        (3, DrivePolicy::Tangent, 0.0, "continuous summary from the maps, 3 rollers, tangent"),
        (3, DrivePolicy::Exact, 2.0, "continuous summary from the maps, 3 rollers, spin 2 rad/s"),
    ] {
        let (slips, b, off) = maps(n, drive, spin);
        c.bench_function(name, |bench| {
            bench.iter(|| continuous_summary(black_box(&slips).iter().copied(), black_box(&b), &off, 1.0))
        });
    }
    let (slips, _, _) = maps(3, DrivePolicy::Exact, 0.0);
    c.bench_function("one contact's slip over the circle, no spin", |b| {
        b.iter(|| slip_circle(black_box(&slips[0].0), &slips[0].1))
    });
    let (slips, _, _) = maps(3, DrivePolicy::Exact, 2.0);
    c.bench_function("one contact's slip over the circle, spin 2 rad/s", |b| {
        b.iter(|| slip_circle(black_box(&slips[0].0), &slips[0].1))
    });
}

/// From the angles to the summary's metrics over every heading: K, the linear response
/// (`exact` drive) and the continuous summary; the issue's `continuous summary, N rollers`.
fn from_angles<M: Measurement + 'static>(c: &mut Criterion<M>) {
    for (n, spin, name) in [
        (3, 0.0, "continuous summary, 3 rollers"),
        (8, 0.0, "continuous summary, 8 rollers"),
        (3, 2.0, "continuous summary, 3 rollers, spin 2 rad/s"),
    ] {
        // As the design loop does it (D is regular): the response rebuilt in place from the
        // frames, without K or the contacts, no allocation.
        let layout = layout(n);
        let mut response = CircleResponse::new(&Kinematics::new(&layout), DrivePolicy::Exact, false);
        c.bench_function(name, |b| {
            b.iter(|| {
                let rollers = black_box(&layout.rollers);
                assert!(response.rebuild_exact_of_rollers(layout.radius, rollers, frames(rollers), false));
                response_summary(&response, 1.0, spin)
            })
        });
    }
    let layout = layout(3);
    c.bench_function("continuous summary, 3 rollers, fresh K and response", |b| {
        b.iter(|| {
            let kin = Kinematics::new(black_box(&layout));
            let response = CircleResponse::new(&kin, DrivePolicy::Exact, false);
            response_summary(&response, 1.0, 0.0)
        })
    });
    // The same with K: the contacts and K rebuilt in place, the circle response from them
    // (under `exact` with D regular from the contacts' D and E, as in the design loop's K path)
    // and the summary. No allocation.
    for (n, name) in [
        (3, "continuous summary, 3 rollers, K rebuilt in place"),
        (8, "continuous summary, 8 rollers, K rebuilt in place"),
    ] {
        let layout = self::layout(n);
        let mut kin = Kinematics::new(&layout);
        let mut circle = CircleResponse::new(&kin, DrivePolicy::Exact, false);
        c.bench_function(name, |b| {
            b.iter(|| {
                kin.rebuild(layout.radius, black_box(&layout.rollers));
                circle.rebuild(&kin, DrivePolicy::Exact, false);
                response_summary(&circle, 1.0, 0.0)
            })
        });
    }
    let mut kin = Kinematics::new(&layout);
    let mut response = LinearResponse::new(&kin, DrivePolicy::Exact, false);
    c.bench_function("K + linear response rebuilt in place, 3 rollers, exact", |b| {
        b.iter(|| {
            kin.rebuild(layout.radius, black_box(&layout.rollers));
            response.rebuild(&kin, DrivePolicy::Exact, false);
        })
    });
    let mut circle = CircleResponse::new(&kin, DrivePolicy::Exact, false);
    let mut contacts = Vec::new();
    c.bench_function("contacts + circle response rebuilt in place, 3 rollers, exact", |b| {
        b.iter(|| {
            contacts.clear();
            contacts.extend(contacts_of(layout.radius, black_box(&layout.rollers)));
            circle.rebuild_exact(layout.radius, &contacts, false)
        })
    });
    c.bench_function("K rebuilt in place, 3 rollers", |b| {
        b.iter(|| kin.rebuild(layout.radius, black_box(&layout.rollers)))
    });
    let kin = Kinematics::new(&layout);
    let response = CircleResponse::new(&kin, DrivePolicy::Exact, false);
    c.bench_function("continuous summary from the circle response, 3 rollers, exact", |b| {
        b.iter(|| response_summary(black_box(&response), 1.0, 0.0))
    });
    // The whole summary as the optimiser gets it (with rank, conditions, no-slip dimension and
    // the feasibility count), against the 360 sampled headings it replaces.
    let model = Model { slip: SlipModel::LeastSquares, drive: DrivePolicy::Exact };
    let all = CommandSet::Motions(Motions::from_spec(MotionSpec {
        speed: 1.0,
        spin: Spin::Fixed(0.0),
        headings: Headings::All,
    }));
    let sampled = CommandSet::sweep(1.0, 0.0, 0.0, 360.0, 360);
    for (commands, name) in
        [(&all, "summarize, 3 rollers, headings all"), (&sampled, "summarize, 3 rollers, 360 sampled headings")]
    {
        c.bench_function(name, |b| {
            b.iter(|| summarize(&Kinematics::new(black_box(&layout)), commands, model).unwrap())
        });
    }
}

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), in nanoseconds.
struct ThreadCpuTime;

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, time: *mut Timespec) -> i32;
}

fn thread_cpu_ns() -> u64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec { sec: 0, nsec: 0 };
    // SAFETY: clock_gettime writes one timespec (two 64-bit fields on x86-64 Linux) into `t`.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(rc, 0, "clock_gettime failed");
    t.sec as u64 * 1_000_000_000 + t.nsec as u64
}

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, start: u64) -> u64 {
        thread_cpu_ns() - start
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &Nanoseconds
    }
}

/// CPU nanoseconds, shown as "ns cpu" or "µs cpu".
struct Nanoseconds;

impl ValueFormatter for Nanoseconds {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        if typical < 1e3 {
            "ns cpu"
        } else {
            values.iter_mut().for_each(|v| *v /= 1e3);
            "µs cpu"
        }
    }
    fn scale_throughputs(&self, _: f64, _: &Throughput, values: &mut [f64]) -> &'static str {
        values.iter_mut().for_each(|v| *v = 1e9 / *v);
        "runs/s cpu"
    }
    fn scale_for_machines(&self, _: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn benches() {
    if std::env::var("SPHEREDRIVE_BENCH_CLOCK").as_deref() == Ok("cpu") {
        let mut c = Criterion::default().with_measurement(ThreadCpuTime).configure_from_args();
        from_maps(&mut c);
        from_angles(&mut c);
    } else {
        let mut c = Criterion::default().with_measurement(WallTime).configure_from_args();
        from_maps(&mut c);
        from_angles(&mut c);
    }
}

criterion_main!(benches);
