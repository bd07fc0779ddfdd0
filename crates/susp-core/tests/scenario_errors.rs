//! Malformed scenarios: every error names the file, the dotted key, the line and column of the
//! offending key or value, and the allowed range or values; no input makes the parser panic.
//!
//! Lines and columns are not hard-coded: they are looked up in the scenario text from the
//! offending token itself, so the expectation is independent of the parser.

use susp_core::scenario::{Runs, Scenario, ScenarioError};

const FILE: &str = "bad.toml";

/// A valid scenario that the malformed ones are variations of.
const BASE: &str = r#"name = "base"

[sim]
duration = 2.0
dt = 1e-3
log_rate = 100.0

[vehicle]
model = "quarter-car"
preset = "alleyne-hedrick"

[road]
kind = "sine"
amplitude = 0.01
frequency = 1.0

[controller]
kind = "passive"
"#;

fn err(text: &str) -> ScenarioError {
    match Scenario::parse(text, Some(FILE)) {
        Ok(s) => panic!(
            "expected an error, parsed {:?}\n--- scenario:\n{text}",
            s.name
        ),
        Err(e) => {
            assert_eq!(e.file.as_deref(), Some(FILE), "{e}");
            e
        }
    }
}

/// 1-based (line, column) of the `nth` occurrence of `needle` in `text`.
fn pos_nth(text: &str, needle: &str, nth: usize) -> (usize, usize) {
    let at = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` not in the scenario"))
        .0;
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
    (line, col)
}

fn pos(text: &str, needle: &str) -> (usize, usize) {
    pos_nth(text, needle, 0)
}

/// Asserts key, line and column and that `message` + `help` contain every one of `words`.
#[track_caller]
fn check(e: &ScenarioError, key: &str, at: (usize, usize), words: &[&str]) {
    assert_eq!(e.key, key, "key of: {e}");
    assert_eq!((e.line, e.column), at, "line:column of: {e}");
    let shown = e.to_string();
    assert!(
        shown.starts_with(&format!("{FILE}:{}:{}: `{key}`", at.0, at.1)),
        "display: {shown}"
    );
    for w in words {
        assert!(shown.contains(w), "`{w}` missing from: {shown}");
    }
}

/// BASE with `from` replaced by `to` (which must occur exactly once).
fn edit(from: &str, to: &str) -> String {
    assert_eq!(BASE.matches(from).count(), 1, "`{from}` must occur once");
    BASE.replace(from, to)
}

#[test]
fn base_is_valid() {
    let s = Scenario::parse(BASE, Some(FILE)).expect("BASE parses");
    assert_eq!(s.name, "base");
    assert_eq!(s.config.steps(), 2000);
}

#[test]
fn typo_of_a_required_key_suggests_it() {
    let t = edit("duration = 2.0", "dutation = 2.0");
    let e = err(&t);
    check(
        &e,
        "sim.dutation",
        pos(&t, "dutation"),
        &["unknown key `dutation`"],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `duration`?"), "{e}");
}

#[test]
fn typo_of_an_optional_key_suggests_it() {
    let t = edit("log_rate = 100.0", "lograte = 100.0");
    let e = err(&t);
    check(
        &e,
        "sim.lograte",
        pos(&t, "lograte"),
        &["unknown key `lograte`"],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `log_rate`?"), "{e}");

    let t = edit("frequency = 1.0", "frequncy = 1.0");
    let e = err(&t);
    check(
        &e,
        "road.frequncy",
        pos(&t, "frequncy"),
        &["unknown key `frequncy` in [road]", "(0, 1000] Hz"],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `frequency`?"), "{e}");

    let t = edit("frequency = 1.0", "frequency = 1.0\nstrat = 0.5");
    let e = err(&t);
    check(
        &e,
        "road.strat",
        pos(&t, "strat"),
        &["unknown key `strat` for road kind \"sine\""],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `start`?"), "{e}");

    let t = edit("model = ", "modle = ");
    let e = err(&t);
    check(
        &e,
        "vehicle.modle",
        pos(&t, "modle"),
        &["unknown key `modle`"],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `model`?"), "{e}");
}

#[test]
fn key_of_another_road_kind_is_not_suggested_as_itself() {
    // `height` is a bump key: on a sine road the help must not say "did you mean `height`?".
    let t = edit("frequency = 1.0", "frequency = 1.0\nheight = 0.05");
    let e = err(&t);
    check(
        &e,
        "road.height",
        pos(&t, "height"),
        &["unknown key `height`", "sine"],
    );
    let help = e.help.clone().unwrap_or_default();
    assert!(!help.contains("`height`"), "{e}");
    for k in ["kind", "amplitude", "frequency", "start"] {
        assert!(help.contains(k), "valid sine keys listed: {e}");
    }
}

#[test]
fn unknown_table() {
    let t = format!("{BASE}\n[limts]\ntravel = 0.08\n");
    let e = err(&t);
    check(
        &e,
        "limts",
        pos(&t, "limts"),
        &["unknown table `limts`", "sim, vehicle, road"],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean `limits`?"));

    let t = format!("{BASE}\n[plotting]\nx = 1\n");
    let e = err(&t);
    check(
        &e,
        "plotting",
        pos(&t, "plotting"),
        &["unknown table `plotting`"],
    );
}

#[test]
fn missing_required_keys() {
    let t = edit("duration = 2.0\n", "");
    let e = err(&t);
    check(
        &e,
        "sim.duration",
        pos(&t, "sim"),
        &["missing required key `duration` in [sim]", "(0, 1000000] s"],
    );

    let t = edit("model = \"quarter-car\"\n", "");
    let e = err(&t);
    check(
        &e,
        "vehicle.model",
        pos(&t, "vehicle"),
        &[
            "missing required key `model`",
            "\"quarter-car\", \"quarter-car-hydraulic\"",
        ],
    );

    let t = edit("kind = \"sine\"\n", "");
    let e = err(&t);
    check(
        &e,
        "road.kind",
        pos(&t, "road"),
        &[
            "missing required key `kind`",
            "\"flat\", \"sine\", \"bump\", \"iso8608\"",
        ],
    );

    let t = edit("amplitude = 0.01\n", "");
    let e = err(&t);
    check(
        &e,
        "road.amplitude",
        pos(&t, "road"),
        &["missing required key `amplitude`", "[0, 1] m"],
    );

    let t = BASE.replace("name = \"base\"\n", "");
    let e = err(&t);
    check(
        &e,
        "name",
        (1, 1),
        &["missing required key `name` in the top level", "a string"],
    );
}

#[test]
fn missing_tables() {
    let t = edit("[sim]\nduration = 2.0\ndt = 1e-3\nlog_rate = 100.0\n", "");
    let e = err(&t);
    check(&e, "sim", (1, 1), &["missing table [sim]", "duration"]);

    let t = edit(
        "[road]\nkind = \"sine\"\namplitude = 0.01\nfrequency = 1.0\n",
        "",
    );
    let e = err(&t);
    check(&e, "road", (1, 1), &["missing table [road]", "\"iso8608\""]);
}

#[test]
fn wrong_types() {
    let t = edit("duration = 2.0", "duration = \"2 s\"");
    let e = err(&t);
    check(
        &e,
        "sim.duration",
        pos(&t, "\"2 s\""),
        &["expected a number in (0, 1000000] s", "got string \"2 s\""],
    );

    let t = edit("model = \"quarter-car\"", "model = 4");
    let e = err(&t);
    check(
        &e,
        "vehicle.model",
        pos(&t, "4"),
        &["got integer 4", "\"quarter-car-hydraulic\""],
    );

    let t = edit("[sim]\nduration = 2.0\ndt = 1e-3\nlog_rate = 100.0\n", "")
        .replace("name = \"base\"", "name = \"base\"\nsim = 3");
    let e = err(&t);
    check(&e, "sim", pos(&t, "3"), &["must be a table"]);

    let t = BASE.replace("name = \"base\"", "name = 7");
    let e = err(&t);
    check(
        &e,
        "name",
        pos(&t, "7"),
        &["expected a string", "got integer 7"],
    );
}

#[test]
fn negative_mass() {
    let t = edit(
        "preset = \"alleyne-hedrick\"",
        "preset = \"alleyne-hedrick\"\nms = -3",
    );
    let e = err(&t);
    check(
        &e,
        "vehicle.ms",
        pos(&t, "= -3").add_col(2),
        &[
            "-3 kg is out of range",
            "sprung (quarter body) mass",
            "(0, 100000] kg",
        ],
    );
}

#[test]
fn non_positive_dt() {
    for bad in ["0.0", "-1e-3", "0"] {
        let t = edit("dt = 1e-3", &format!("dt = {bad}"));
        let e = err(&t);
        check(
            &e,
            "sim.dt",
            pos(&t, &format!("= {bad}")).add_col(2),
            &["out of range", "(0, 1] s"],
        );
    }
    let t = edit("dt = 1e-3", "dt = nan");
    let e = err(&t);
    check(
        &e,
        "sim.dt",
        pos(&t, "nan"),
        &["NaN s is out of range", "(0, 1] s"],
    );
}

trait AddCol {
    fn add_col(self, n: usize) -> Self;
}
impl AddCol for (usize, usize) {
    fn add_col(self, n: usize) -> Self {
        (self.0, self.1 + n)
    }
}

#[test]
fn dt_too_large_for_the_fastest_mode() {
    let t = r#"name = "stiff"
[sim]
duration = 1.0
dt = 0.02
log_rate = 50.0
[vehicle]
model = "quarter-car-hydraulic"
[road]
kind = "flat"
[controller]
kind = "open-loop"
waveform = "constant"
"#;
    let e = err(t);
    check(
        &e,
        "sim.dt",
        pos(t, "0.02"),
        &[
            "too large for the fastest mode",
            "quarter-car-hydraulic",
            "|λ| =",
            "rad/s",
            "dopri5",
        ],
    );
    // The same step is fine for the adaptive integrator.
    let ok = t.replace("dt = 0.02", "dt = 0.02\nmethod = \"dopri5\"");
    Scenario::parse(&ok, None).expect("dopri5 has no fixed-step limit");
}

#[test]
fn unknown_iso_class() {
    let t = r#"name = "iso"
[sim]
duration = 1.0
[vehicle]
model = "quarter-car"
[road]
kind = "iso8608"
class = "Z"
speed = 20.0
"#;
    let e = err(t);
    // "Z" is one edit from every class: no letter is a better guess than another.
    assert_eq!(e.help, None, "{e}");
    check(
        &e,
        "road.class",
        pos(t, "\"Z\""),
        &[
            "unknown ISO 8608 class",
            "\"Z\"",
            "\"A\", \"B\", \"C\", \"D\", \"E\", \"F\", \"G\", \"H\"",
        ],
    );
    let lower = t.replace("\"Z\"", "\"c\"");
    let e = err(&lower);
    assert_eq!(e.help.as_deref(), Some("did you mean \"C\"?"), "{e}");

    let neither = t.replace("class = \"Z\"\n", "");
    let e = err(&neither);
    check(
        &e,
        "road.class",
        pos(&neither, "road"),
        &["needs `class`", "gd_n0"],
    );

    let both = t.replace("\"Z\"", "\"C\"\ngd_n0 = 1e-4");
    let e = err(&both);
    check(
        &e,
        "road.gd_n0",
        pos(&both, "1e-4"),
        &["either `class` or `gd_n0`"],
    );
}

#[test]
fn log_rate_must_divide_the_grid_rate() {
    let t = edit("log_rate = 100.0", "log_rate = 300.0");
    let e = err(&t);
    check(
        &e,
        "sim.log_rate",
        pos(&t, "300.0"),
        &["300 Hz is not 1/dt divided by a whole number"],
    );
    let help = e.help.as_deref().unwrap_or_default();
    assert!(help.contains("1000 Hz") && help.contains("333"), "{e}");

    let t = edit("log_rate = 100.0", "log_rate = 2000.0");
    let e = err(&t);
    check(&e, "sim.log_rate", pos(&t, "2000.0"), &["not 1/dt divided"]);

    let t = edit("kind = \"passive\"", "kind = \"passive\"\nrate = 700.0");
    let e = err(&t);
    check(&e, "controller.rate", pos(&t, "700.0"), &["rate = 700 Hz"]);
}

#[test]
fn duration_must_be_whole_steps() {
    let t = edit("duration = 2.0", "duration = 2.0005");
    let e = err(&t);
    check(
        &e,
        "sim.duration",
        pos(&t, "2.0005"),
        &["not a whole number of steps"],
    );

    let t = edit("dt = 1e-3", "dt = 0.5").replace("duration = 2.0", "duration = 0.25");
    let e = err(&t);
    check(&e, "sim.dt", pos(&t, "0.5"), &["longer than duration"]);
}

#[test]
fn metrics_window_outside_duration() {
    let t = format!("{BASE}\n[metrics]\nwindow = [1.0, 5.0]\n");
    let e = err(&t);
    check(
        &e,
        "metrics.window",
        pos(&t, "[1.0, 5.0]"),
        &["[1, 5] s must lie inside [0, duration = 2] s"],
    );

    let t = format!("{BASE}\n[metrics]\nwindow = [-1.0, 1.0]\n");
    let e = err(&t);
    check(&e, "metrics.window", pos(&t, "[-1.0"), &["must lie inside"]);

    let t = format!("{BASE}\n[metrics]\nwindow = [1.5, 0.5]\n");
    let e = err(&t);
    check(
        &e,
        "metrics.window",
        pos(&t, "[1.5"),
        &["a pair [t0, t1] with t0 < t1 s"],
    );
}

#[test]
fn hydraulic_parameter_on_the_linear_model() {
    let t = edit(
        "preset = \"alleyne-hedrick\"",
        "preset = \"alleyne-hedrick\"\nps = 1e7",
    );
    let e = err(&t);
    check(
        &e,
        "vehicle.ps",
        pos(&t, "1e7"),
        &[
            "actuator parameter of model \"quarter-car-hydraulic\"",
            "not of \"quarter-car\"",
        ],
    );
}

#[test]
fn skyhook_on_the_hydraulic_model() {
    let t = edit(
        "model = \"quarter-car\"",
        "model = \"quarter-car-hydraulic\"",
    )
    .replace("dt = 1e-3", "dt = 1e-4")
    .replace("kind = \"passive\"", "kind = \"skyhook\"\nc_sky = 3000.0");
    let e = err(&t);
    check(
        &e,
        "controller.kind",
        pos(&t, "\"skyhook\""),
        &[
            "needs model \"quarter-car\"",
            "not \"quarter-car-hydraulic\"",
        ],
    );
}

#[test]
fn bump_without_duration_or_length() {
    let bump = |keys: &str| {
        edit(
            "kind = \"sine\"\namplitude = 0.01\nfrequency = 1.0\n",
            &format!("kind = \"bump\"\nheight = 0.05\n{keys}"),
        )
    };
    let t = bump("");
    let e = err(&t);
    check(
        &e,
        "road.duration",
        pos(&t, "road"),
        &["`duration` (s), or `length` (m) and `speed` (m/s)"],
    );

    let t = bump("length = 1.0\n");
    let e = err(&t);
    check(
        &e,
        "road.length",
        pos(&t, "1.0\n"),
        &["`length` needs `speed`"],
    );

    let t = bump("duration = 0.1\nlength = 1.0\nspeed = 10.0\n");
    let e = err(&t);
    check(&e, "road.duration", pos(&t, "0.1"), &["not both"]);

    let ok = bump("length = 1.0\nspeed = 10.0\n");
    let s = Scenario::parse(&ok, None).expect("length with speed is a bump");
    match s.road {
        susp_core::scenario::RoadSpec::Bump(b) => assert!((b.duration - 0.1).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
}

#[test]
fn toml_syntax_error() {
    let t = edit("dt = 1e-3", "dt = = 1e-3");
    let e = err(&t);
    assert_eq!(e.key, "");
    let (line, _) = pos(&t, "dt = =");
    assert_eq!(e.line, line, "{e}");
    // The second `=` (or the value after the first one) is where the parser stops.
    assert!((5..=6).contains(&e.column), "{e}");
    assert!(e.message.starts_with("TOML syntax error"), "{e}");
    assert!(
        e.to_string()
            .starts_with(&format!("{FILE}:{line}:{}: TOML syntax error", e.column))
    );

    let t = "name = \"unterminated\n[sim]\n";
    let e = err(t);
    assert_eq!((e.line, e.key.as_str()), (1, ""), "{e}");
    assert!(e.message.starts_with("TOML syntax error"), "{e}");

    let t = format!("{BASE}[sim]\nduration = 3.0\n");
    let e = err(&t);
    assert!(
        e.message.contains("TOML syntax error"),
        "duplicate table: {e}"
    );
    assert_eq!(e.line, pos_nth(&t, "[sim]", 1).0, "{e}");
}

#[test]
fn seed_must_be_an_integer() {
    let t = r#"name = "iso"
[sim]
duration = 1.0
[vehicle]
model = "quarter-car"
[road]
kind = "iso8608"
class = "C"
speed = 20.0
seed = 1.5
"#;
    let e = err(t);
    check(
        &e,
        "road.seed",
        pos(t, "1.5"),
        &[
            "expected an integer in [0, 9223372036854775807]",
            "got float 1.5",
        ],
    );

    let neg = t.replace("1.5", "-4");
    let e = err(&neg);
    check(&e, "road.seed", pos(&neg, "-4"), &["-4 is out of range"]);
}

#[test]
fn unknown_choice_value_suggests_the_nearest() {
    let t = edit("kind = \"passive\"", "kind = \"skyhok\"");
    let e = err(&t);
    check(
        &e,
        "controller.kind",
        pos(&t, "\"skyhok\""),
        &["\"passive\", \"skyhook\", \"open-loop\""],
    );
    assert_eq!(e.help.as_deref(), Some("did you mean \"skyhook\"?"));

    let t = edit("dt = 1e-3", "dt = 1e-3\nmethod = \"euler\"");
    let e = err(&t);
    check(
        &e,
        "sim.method",
        pos(&t, "\"euler\""),
        &["\"rk4\", \"dopri5\""],
    );
}

#[test]
fn errors_without_a_file_name() {
    let e = Scenario::parse("name = 1", None).unwrap_err();
    assert!(e.to_string().starts_with("<scenario>:1:8: `name`"), "{e}");
    let e = Scenario::parse("", None).unwrap_err();
    assert!(
        e.message.contains("name") || e.message.contains("sim"),
        "{e}"
    );
}

#[test]
fn resolved_holds_preset_values_and_defaults() {
    let s = Scenario::parse(BASE, Some(FILE)).unwrap();
    let r = &s.resolved;
    let get = |t: &str, k: &str| {
        r[t].get(k)
            .unwrap_or_else(|| panic!("{t}.{k} not resolved"))
            .clone()
    };
    // Preset values (alleyne-hedrick, Alleyne & Hedrick).
    assert_eq!(get("vehicle", "ms").as_float(), Some(290.0));
    assert_eq!(get("vehicle", "mu").as_float(), Some(59.0));
    assert_eq!(get("vehicle", "ks").as_float(), Some(16_812.0));
    assert_eq!(get("vehicle", "kt").as_float(), Some(190_000.0));
    assert_eq!(get("vehicle", "bt").as_float(), Some(0.0));
    // The linear model resolves no actuator parameters.
    assert!(r["vehicle"].get("ps").is_none());
    // Defaults.
    assert_eq!(get("sim", "method").as_str(), Some("rk4"));
    assert_eq!(get("sim", "rtol").as_float(), Some(1e-6));
    assert_eq!(get("sim", "atol").as_float(), Some(1e-9));
    assert_eq!(get("road", "start").as_float(), Some(0.0));
    assert_eq!(r["description"].as_str(), Some(""));
    // Given values are kept, integers as floats.
    let s2 = Scenario::parse(&edit("duration = 2.0", "duration = 2"), None).unwrap();
    assert_eq!(s2.resolved["sim"]["duration"].as_float(), Some(2.0));

    // Overrides win over the preset; the hydraulic model resolves its actuator too.
    let t = edit(
        "model = \"quarter-car\"",
        "model = \"quarter-car-hydraulic\"\nms = 300.0",
    )
    .replace("dt = 1e-3", "dt = 1e-4");
    let s = Scenario::parse(&t, None).unwrap();
    assert_eq!(s.resolved["vehicle"]["ms"].as_float(), Some(300.0));
    assert_eq!(
        s.resolved["vehicle"]["ps"].as_float(),
        Some(s.vehicle.hyd.ps)
    );
    assert_eq!(
        s.resolved["vehicle"]["tau"].as_float(),
        Some(s.vehicle.hyd.tau)
    );
    assert!(s.vehicle.hyd.ps > 0.0);
}

/// Every shipped scenario, read from the repository.
fn shipped() -> Vec<(String, String)> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let mut out = Vec::new();
    let mut dirs = vec![std::path::PathBuf::from(root)];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                out.push((
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    assert!(out.len() >= 5, "shipped scenarios found: {}", out.len());
    out
}

#[test]
fn shipped_scenarios_and_their_resolved_form_parse() {
    // A file with [[variant]]s: every variant.
    let runs = shipped().into_iter().flat_map(|(path, text)| {
        let runs = Scenario::parse_runs(&text, Some(&path), Runs::All);
        runs.unwrap_or_else(|e| panic!("{e}"))
            .into_iter()
            .map(move |s| (path.clone(), s))
    });
    for (path, s) in runs {
        // The resolved table is itself a valid scenario describing the same run.
        let again = Scenario::from_table(&s.resolved, Some(&path))
            .unwrap_or_else(|e| panic!("resolved form of {path} does not parse: {e}"));
        assert_eq!(again.sim, s.sim, "{path}");
        assert_eq!(again.vehicle, s.vehicle, "{path}");
        assert_eq!(again.road, s.road, "{path}");
        assert_eq!(again.controller, s.controller, "{path}");
        assert_eq!(again.window, s.window, "{path}");
        assert_eq!(again.travel_limit, s.travel_limit, "{path}");
        assert_eq!(again.resolved, s.resolved, "{path}");
    }
}

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Parses `text` and requires a result rather than a panic; errors must point into the text.
fn no_panic(text: &str, what: &str) {
    let r = std::panic::catch_unwind(|| Scenario::parse(text, Some("fuzz.toml")));
    match r {
        Err(_) => panic!("Scenario::parse panicked on {what}:\n{text}"),
        Ok(Err(e)) => {
            let lines = text.split('\n').count();
            assert!(
                e.line <= lines.max(1),
                "{what}: line {} past the end: {e}",
                e.line
            );
            assert!(!e.message.is_empty(), "{what}");
        }
        Ok(Ok(_)) => {}
    }
}

/// Values of other types and edge cases that replace a key's value.
const EDGE_VALUES: [&str; 26] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "inf",
    "-inf",
    "nan",
    "\"\"",
    "\"x\"",
    "true",
    "[]",
    "[1, 2, 3]",
    "{}",
    "1979-05-27T07:32:00Z",
    "9223372036854775807",
    "-9223372036854775808",
    "0x7fffffffffffffff",
    "1e-320",
    "[2.0, 1.0]",
    "[0.0, 1e9]",
    "\"quarter-car-hydraulic\"",
    "\"dopri5\"",
    "\"iso8608\"",
    "\"open-loop\"",
    "\"skyhook\"",
    "\"bump\"",
];

/// Shipped scenarios whose validation solves a large design: an H∞ synthesis on the full car
/// (10 s a parse in a debug build), with weighting filters (1.2 s) and on the fast-valve car
/// (0.5 s). Perturbing each of them a few hundred times would cost minutes in debug and test
/// nothing new: their keys are the H∞ keys that `hinf-bump.toml` and `hinf-iso.toml` (0.1–0.2 s)
/// are perturbed with, and the models' keys come with the other scenarios of those models. The
/// parse of each intact file is in `shipped_scenarios_and_their_resolved_form_parse`, and the
/// release CLI's fuzz (`tests/python/test_fuzz.py`) draws its cases from every shipped file.
const COSTLY_DESIGNS: &[&str] = &[
    "hinf-full-car-bump.toml",
    "hinf-filters-bump.toml",
    "hinf-force-actuator-bump.toml",
];

#[test]
fn parse_never_panics_on_perturbed_scenarios() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut cases = 0;
    let perturbed = shipped()
        .into_iter()
        .filter(|(path, _)| !COSTLY_DESIGNS.iter().any(|c| path.ends_with(c)));
    for (path, text) in perturbed {
        let lines: Vec<&str> = text.lines().collect();
        // Every line deleted in turn, and every line duplicated.
        for i in 0..lines.len() {
            let mut v = lines.clone();
            v.remove(i);
            no_panic(&v.join("\n"), &format!("{path} without line {}", i + 1));
            let mut v = lines.clone();
            v.insert(i, lines[i]);
            no_panic(&v.join("\n"), &format!("{path} with line {} twice", i + 1));
            cases += 2;
        }
        // Every value replaced by values of other types and edge cases.
        for (i, l) in lines.iter().enumerate() {
            let Some((k, _)) = l.split_once(" = ") else {
                continue;
            };
            // Five of the edge values per key, drawn by the seeded generator: across the
            // shipped scenarios every value meets every kind of key, at a fifth of the cost.
            for _ in 0..5 {
                let v = EDGE_VALUES[rng.below(EDGE_VALUES.len())];
                let mut w = lines.clone();
                let line = format!("{k} = {v}");
                w[i] = &line;
                no_panic(&w.join("\n"), &format!("{path}:{}: {line}", i + 1));
                cases += 1;
            }
        }
        // Random byte-level mutations (kept valid UTF-8 by replacing invalid sequences; the
        // CLI's fuzz test in tests/python/test_fuzz.py feeds invalid UTF-8 too).
        let bytes = text.as_bytes();
        for _ in 0..100 {
            let mut b = bytes.to_vec();
            for _ in 0..1 + rng.below(4) {
                let at = rng.below(b.len());
                match rng.below(3) {
                    0 => b[at] = (rng.next() & 0xff) as u8,
                    1 => {
                        b.remove(at);
                    }
                    _ => b.insert(at, b"=[]{}\"'.,#\n\\ 0e-x\xc3\xa9"[rng.below(19)]),
                }
            }
            let s = String::from_utf8_lossy(&b);
            no_panic(&s, "a mutated shipped scenario");
            cases += 1;
        }
    }
    assert!(cases > 1000, "{cases}");
}

#[test]
fn parse_never_panics_on_random_text() {
    let mut rng = Rng(0x0ddb_a11c_0ffe_e042);
    let alphabet: Vec<char> = "abcdefghijklmnopqrstuvwxyz_-.0123456789 =\"'[]{},#\n\t\r\\+éλ\u{0}"
        .chars()
        .collect();
    for _ in 0..3000 {
        let n = rng.below(120);
        let s: String = (0..n)
            .map(|_| alphabet[rng.below(alphabet.len())])
            .collect();
        no_panic(&s, "random text");
        // Random raw bytes, lossily decoded.
        let b: Vec<u8> = (0..n).map(|_| (rng.next() & 0xff) as u8).collect();
        no_panic(&String::from_utf8_lossy(&b), "random bytes");
    }
    // Valid-looking skeletons with random keys in every table.
    let keys = [
        "duration", "dt", "kind", "model", "class", "seed", "window", "travel", "ms", "ps",
        "c_sky", "rate",
    ];
    for _ in 0..2000 {
        let mut s = String::from("name = \"r\"\n");
        for table in ["sim", "vehicle", "road", "controller", "limits", "metrics"] {
            s += &format!("[{table}]\n");
            for _ in 0..rng.below(4) {
                let v = [
                    "1",
                    "0.001",
                    "-2",
                    "\"C\"",
                    "\"quarter-car\"",
                    "\"iso8608\"",
                    "[0.0, 1.0]",
                    "1e-9",
                    "100",
                ][rng.below(9)];
                s += &format!("{} = {v}\n", keys[rng.below(keys.len())]);
            }
        }
        no_panic(&s, "random skeleton");
    }
}
