//! The MJCF export places every roller tangent to the sphere at q_i with its axis along η_i
//! (to 1e-9), drives it at v_i / ρ, presses it towards the centre, and refuses omniwheels.
//! Checked by parsing the XML and recomputing the geometry from the paper's eqs. 5-7.

use std::fs;

use nalgebra::Vector3;
use serde_json::Value;

mod common;
use common::{bin, problem};

fn vec3(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

#[test]
fn every_roller_touches_the_sphere_at_its_contact_point_along_its_axis() {
    let dir = tempfile::tempdir().unwrap();
    let xml_path = dir.path().join("model.xml");
    let out = bin()
        .args(["export", "mjcf", &problem("holder-exact.yaml"), "--command", "5", "-o", xml_path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let sim = bin().args(["simulate", &problem("holder-exact.yaml"), "--json"]).output().unwrap();
    let sim: Value = serde_json::from_slice(&sim.stdout).unwrap();
    let speeds: Vec<f64> =
        sim["commands"][5]["roller_speeds"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let text = fs::read_to_string(&xml_path).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let r = 0.1105;
    let sphere = doc.descendants().find(|n| n.attribute("name") == Some("sphere") && n.has_tag_name("geom")).unwrap();
    assert_eq!(sphere.attribute("size").unwrap().parse::<f64>().unwrap(), r);
    // holder-exact.yaml: (azimuth, elevation, tilt) in degrees.
    let rollers = [(30.0f64, 35.0f64, 25.0f64), (150.0, 20.0, -10.0), (270.0, 40.0, 40.0)];
    for (i, (az, el, tilt)) in rollers.iter().enumerate() {
        let (a, e, t) = (az.to_radians(), el.to_radians(), tilt.to_radians());
        // Paper eqs. 5-7, written out here.
        let q = Vector3::new(e.cos() * a.cos(), e.cos() * a.sin(), e.sin());
        let east = Vector3::new(-a.sin(), a.cos(), 0.0);
        let north = Vector3::new(-e.sin() * a.cos(), -e.sin() * a.sin(), e.cos());
        let eta = east * t.cos() + north * t.sin();
        let n = i + 1;
        let geom = doc.descendants().find(|g| g.attribute("name") == Some(&format!("roller{n}"))).unwrap();
        assert_eq!(geom.attribute("type"), Some("capsule"));
        let ft = vec3(geom.attribute("fromto").unwrap());
        let (p0, p1) = (Vector3::new(ft[0], ft[1], ft[2]), Vector3::new(ft[3], ft[4], ft[5]));
        let rho: f64 = geom.attribute("size").unwrap().parse().unwrap();
        let axis = (p1 - p0).normalize();
        assert!(axis.cross(&eta).norm() < 1e-9, "roller {n}: axis {axis:?} vs η {eta:?}");
        // The capsule's surface touches the sphere at q: its segment passes at distance ρ from
        // r q̂, on the outward normal, so the closest point of the segment to q is q + ρ q̂.
        let contact = q * r;
        let along = (contact - p0).dot(&axis);
        let closest = p0 + axis * along;
        assert!(along > 0.0 && along < (p1 - p0).norm(), "the contact is within the capsule's length");
        assert!((closest - (contact + q * rho)).norm() < 1e-9, "roller {n}: {closest:?}");
        assert!((closest.norm() - (r + rho)).abs() < 1e-9);
        let hinge = doc.descendants().find(|j| j.attribute("name") == Some(&format!("roller{n}_spin"))).unwrap();
        let h = vec3(hinge.attribute("axis").unwrap());
        assert!(Vector3::new(h[0], h[1], h[2]).cross(&eta).norm() < 1e-9);
        let slide = doc.descendants().find(|j| j.attribute("name") == Some(&format!("roller{n}_press"))).unwrap();
        let s = vec3(slide.attribute("axis").unwrap());
        assert!((Vector3::new(s[0], s[1], s[2]) + q).norm() < 1e-9, "pressed along −q̂");
        // The keyframe drives roller n at v_n / ρ (after its preload).
        let key = doc.descendants().find(|k| k.has_tag_name("key")).unwrap();
        let ctrl = vec3(key.attribute("ctrl").unwrap());
        assert!((ctrl[2 * i + 1] - speeds[i] / rho).abs() < 1e-9 * (1.0 + ctrl[2 * i + 1].abs()));
    }
}

#[test]
fn omniwheels_are_refused_with_a_reason() {
    let out = bin().args(["export", "mjcf", &problem("ballbot.yaml")]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("omniwheel"), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty());
}

#[test]
fn a_negative_speed_scale_gets_the_tools_own_message() {
    // Written as two arguments (`--speed-scale -1`), not only as `--speed-scale=-1`.
    let out = bin().args(["export", "mjcf", &problem("paper.yaml"), "--speed-scale", "-1"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--speed-scale -1: must be a positive number"), "{err}");
    assert!(out.stdout.is_empty());
}
