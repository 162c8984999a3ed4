//! `spheredrive explore`: a local page (127.0.0.1 only) with a slider per free parameter; on
//! every move the page asks the server for the report's figures and numbers at that point
//! (docs/json.md, "explorer API"). The page itself is one self-contained file (`page.html`:
//! HTML, CSS and script inline, nothing fetched from elsewhere); all mathematics stays here.

use std::io::Read;
use std::path::Path;

use serde::Deserialize;
use serde_json::json;
use spheredrive::Keyword;
use spheredrive::design::Design;
use spheredrive::landscape::{Map, Slice, around, parameters};
use spheredrive::report::explore::{point, problem_file, sliders};
use spheredrive::report::map::{map_svg, slice_figure};
use tiny_http::{Header, Method, Request, Response, Server};

use super::Failure;
use super::io::{load, out};

/// The page.
const PAGE: &str = include_str!("page.html");

/// Grid points per axis of the page's map.
const MAP_RESOLUTION: usize = 101;

/// Largest request body read (bytes).
const MAX_BODY: u64 = 1 << 20;

/// How far on either side of the current point "optimise from here" searches, as a fraction
/// of each parameter's range.
const WINDOW: f64 = 0.25;

/// The explorer's state: the design and the current point (radians).
struct Explorer {
    name: String,
    design: Design,
    current: Vec<f64>,
    /// The map (two parameters or more) or the slice (one) through the first point, and the
    /// indices of its axes.
    map: (String, Vec<usize>),
}

/// A body of `POST /api/evaluate` and `/api/optimize`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointRequest {
    /// The free parameters (degrees), in the order of `/api/state`'s `parameters`.
    params: Vec<f64>,
}

/// An answer: status, content type, body.
type Answer = (u16, &'static str, String);

const JSON: &str = "application/json";

fn bad(status: u16, message: &str) -> Answer {
    (status, JSON, json!({ "error": message }).to_string())
}

/// Runs `explore` until the process is interrupted (Ctrl-C).
pub fn run(file: &Path, port: u16) -> Result<(), Failure> {
    let problem = load(file)?;
    let (design, current) = super::map::subject(&problem, file, false, &[])?;
    let server = Server::http(("127.0.0.1", port))
        .map_err(|e| Failure::Input(format!("--port {port}: cannot listen on 127.0.0.1:{port}: {e}")))?;
    let port = server.server_addr().to_ip().map_or(port, |a| a.port());
    let map = first_map(&design, &current);
    let mut explorer = Explorer { name: problem.name.clone(), design, current, map };
    out(&format!("spheredrive explore: http://127.0.0.1:{port}/ (Ctrl-C ends it)\n"))?;
    for request in server.incoming_requests() {
        explorer.serve(request);
    }
    Ok(())
}

/// The map over the first two free parameters through `through`, or the slice of the only one.
fn first_map(design: &Design, through: &[f64]) -> (String, Vec<usize>) {
    match parameters(design).len() {
        0 => (String::new(), Vec::new()),
        1 => match Slice::new(design, through, 0, MAP_RESOLUTION) {
            Ok(s) => (slice_figure(design, &s).to_svg(), vec![0]),
            Err(_) => (String::new(), Vec::new()),
        },
        _ => match Map::new(design, through, 0, 1, MAP_RESOLUTION, &|| {}) {
            Ok(m) => (map_svg(design, &m), vec![0, 1]),
            Err(_) => (String::new(), Vec::new()),
        },
    }
}

impl Explorer {
    fn serve(&mut self, mut request: Request) {
        let (status, kind, body) = self.answer(&mut request);
        let mut response = Response::from_string(body).with_status_code(status);
        if let Ok(h) = Header::from_bytes("Content-Type", format!("{kind}; charset=utf-8")) {
            response = response.with_header(h);
        }
        if let Ok(h) = Header::from_bytes("Cache-Control", "no-store") {
            response = response.with_header(h);
        }
        let _ = request.respond(response);
    }

    fn answer(&mut self, request: &mut Request) -> Answer {
        let url = request.url().split('?').next().unwrap_or("").to_string();
        match (request.method(), url.as_str()) {
            (Method::Get, "/") => (200, "text/html", PAGE.to_string()),
            (Method::Get, "/api/state") => self.state(),
            (Method::Get, "/api/problem.yaml") => match problem_file(&self.design, &self.name, &self.current) {
                Ok(text) => (200, "text/yaml", text),
                Err(e) => bad(409, &e.to_string()),
            },
            (Method::Post, "/api/evaluate") => match self.read_point(request) {
                Ok(params) => {
                    self.current = params;
                    self.evaluated()
                }
                Err(e) => e,
            },
            (Method::Post, "/api/optimize") => match self.read_point(request) {
                Ok(params) => self.optimised(&params),
                Err(e) => e,
            },
            (_, "/" | "/api/state" | "/api/problem.yaml" | "/api/evaluate" | "/api/optimize") => {
                bad(405, &format!("{} is not allowed on {url}", request.method()))
            }
            _ => bad(
                404,
                &format!(
                    "no such page: {url}; the API is GET /api/state, POST /api/evaluate, POST /api/optimize, GET /api/problem.yaml"
                ),
            ),
        }
    }

    /// The parameters of a request body (radians), checked: one finite number per slider.
    fn read_point(&self, request: &mut Request) -> Result<Vec<f64>, Answer> {
        let mut body = String::new();
        if let Err(e) = request.as_reader().take(MAX_BODY).read_to_string(&mut body) {
            return Err(bad(400, &format!("unreadable body: {e}")));
        }
        let point: PointRequest = serde_json::from_str(&body)
            .map_err(|e| bad(400, &format!("body: {e}; expected {{\"params\": [degrees, …]}}")))?;
        let want = parameters(&self.design).len();
        if point.params.len() != want {
            return Err(bad(
                400,
                &format!("params: {} values, the design has {want} free parameters", point.params.len()),
            ));
        }
        if let Some(k) = point.params.iter().position(|x| !x.is_finite()) {
            return Err(bad(400, &format!("params[{k}] is not a finite number")));
        }
        Ok(point.params.iter().map(|x| x.to_radians()).collect())
    }

    fn state(&self) -> Answer {
        let doc = json!({
            "name": self.name,
            "objective": self.design.objective.name(),
            "parameters": sliders(&self.design),
            "map_svg": self.map.0,
            "map_axes": self.map.1,
            "point": point(&self.design, &self.name, &self.current),
        });
        (200, JSON, doc.to_string())
    }

    fn evaluated(&self) -> Answer {
        match serde_json::to_string(&point(&self.design, &self.name, &self.current)) {
            Ok(text) => (200, JSON, text),
            Err(e) => bad(500, &e.to_string()),
        }
    }

    /// The design search within [`WINDOW`] of `params`; the current point moves to its best.
    fn optimised(&mut self, params: &[f64]) -> Answer {
        let local = around(&self.design, params, WINDOW);
        match spheredrive::design::search::optimize(&local, &|_| {}) {
            Ok(result) => {
                self.current = result.best.params;
                self.evaluated()
            }
            Err(e) => bad(400, &e.to_string()),
        }
    }
}
