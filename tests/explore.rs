//! `spheredrive explore` on loopback: the API answers, bad requests get 400 with a JSON
//! error and the server lives on, the saved problem file simulates to the numbers shown, and
//! a port in use is a located error. Each test starts its own server on a free port and kills
//! it itself; every read has a timeout.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

/// A running explorer, killed when dropped.
struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(problem: &str) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spheredrive"))
        .args(["explore", &common::problem(problem), "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port = line.split("127.0.0.1:").nth(1).and_then(|r| r.split('/').next()).and_then(|p| p.parse().ok());
    let port = port.unwrap_or_else(|| panic!("no URL in {line:?}"));
    Server { child, port }
}

/// One HTTP/1.0 request (no chunked answer): (status, body).
fn request(port: u16, method: &str, path: &str, body: &str) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(60))).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.0\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let status = text.split(' ').nth(1).unwrap().parse().unwrap();
    let body = text.split_once("\r\n\r\n").map_or("", |p| p.1);
    (status, body.to_string())
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

#[test]
fn bad_requests_get_400_and_the_server_lives_on() {
    let server = start("design-paper-holder.yaml");
    for body in ["", "{", "{\"params\": [1]}", "{\"params\": [20, \"x\"]}", "{\"angles\": [20, 0]}", "[1, 2]"] {
        let (status, text) = request(server.port, "POST", "/api/evaluate", body);
        assert_eq!(status, 400, "{body}: {text}");
        assert!(json(&text)["error"].as_str().is_some_and(|e| !e.is_empty()), "{text}");
    }
    assert_eq!(request(server.port, "GET", "/nothing", "").0, 404);
    assert_eq!(request(server.port, "GET", "/api/evaluate", "").0, 405);
    let (status, text) = request(server.port, "GET", "/api/state", "");
    assert_eq!(status, 200);
    let state = json(&text);
    assert_eq!(state["parameters"][0]["name"], "elevation");
    assert!(state["map_svg"].as_str().unwrap().starts_with("<svg"));
    let (status, page) = request(server.port, "GET", "/", "");
    assert_eq!(status, 200);
    // Self-contained: no script, style or font from another address.
    // (The one address in it is the SVG namespace, a name, not a fetch.)
    let outside = page.replace("http://www.w3.org/2000/svg", "");
    assert!(
        !outside.contains("http") && !outside.contains("src=") && !outside.contains("url("),
        "page refers elsewhere"
    );
}

#[test]
fn the_shown_numbers_are_simulate_of_the_saved_file() {
    let server = start("design-paper-holder.yaml");
    let (status, text) = request(server.port, "POST", "/api/evaluate", "{\"params\": [33.3, 12.5]}");
    assert_eq!(status, 200, "{text}");
    let point = json(&text);
    assert_eq!(point["params"], serde_json::json!([33.3, 12.5]));
    let (status, yaml) = request(server.port, "GET", "/api/problem.yaml", "");
    assert_eq!(status, 200);
    let problem = spheredrive::problem::parse(&yaml).unwrap();
    let layout = &problem.layouts().unwrap().first().layout;
    let kin = spheredrive::Kinematics::new(layout);
    let sim = spheredrive::Simulation::run(&kin, &problem.commands, problem.model).unwrap();
    let shown = point["summary"]["peak_slip"].as_f64().unwrap();
    assert!((shown - sim.summary.peak_slip).abs() <= 1e-12, "{shown} vs {}", sim.summary.peak_slip);
    assert!(point["layout_svg"].as_str().unwrap().contains("top view"));
    assert!(point["polar_svg"].as_str().unwrap().starts_with("<svg"));
    // Optimise from here: the search near (33.3°, 12.5°) lowers the objective.
    let (status, text) = request(server.port, "POST", "/api/optimize", "{\"params\": [33.3, 12.5]}");
    assert_eq!(status, 200, "{text}");
    let better = json(&text);
    assert!(better["objective"].as_f64().unwrap() < point["objective"].as_f64().unwrap());
}

#[test]
fn a_port_in_use_is_a_located_error() {
    let taken = std::net::TcpListener::bind(("127.0.0.1", 0)).unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_spheredrive"))
        .args(["explore", &common::problem("design-paper-holder.yaml"), "--port", &port])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("--port {port}: cannot listen on 127.0.0.1:{port}")), "{err}");
    assert_eq!(err.lines().count(), 1);
}
