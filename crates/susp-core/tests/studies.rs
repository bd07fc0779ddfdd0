//! Studies over any key: `[perturbation]` entries `TABLE.KEY` vary keys of [controller], [road]
//! and [limits] as well as [vehicle], are checked against the key's own range with located
//! errors, name their values in the results, and give for every sample what the single run of
//! the same values gives, bit for bit. A choice key (`road.class`) is studied over the options
//! it lists, each checked against the key's own.

use susp_core::engine::sweep::{SweepOptions, nominal_metrics, sweep};
use susp_core::engine::{self, Hooks};
use susp_core::scenario::{Scenario, StudyValue};

/// A sky-hook run on an ISO 8608 road with a travel limit, `{c_sky}`, `{speed}`, `{travel}` and
/// `{seed}` to fill in.
const TEMPLATE: &str = r#"name = "any-key"
[sim]
duration = 0.4
dt = 1e-3
[vehicle]
model = "quarter-car"
preset = "hashemipour-2014"
[road]
kind = "iso8608"
class = "C"
speed = {speed}
seed = {seed}
[controller]
kind = "skyhook"
c_sky = {c_sky}
[limits]
travel = {travel}
"#;

fn text(c_sky: &str, speed: &str, travel: &str, seed: &str) -> String {
    TEMPLATE
        .replace("{c_sky}", c_sky)
        .replace("{speed}", speed)
        .replace("{travel}", travel)
        .replace("{seed}", seed)
}

fn base() -> String {
    text("2500.0", "20.0", "0.08", "1")
}

/// The base with a `[perturbation]` of `entries` (corners unless they say otherwise).
fn with_study(entries: &str) -> String {
    let sampling = match entries.contains("sampling") {
        true => "",
        false => "sampling = \"corners\"\n",
    };
    format!("{}\n[perturbation]\n{sampling}{entries}", base())
}

fn study(entries: &str) -> Scenario {
    Scenario::parse(&with_study(entries), None).unwrap_or_else(|e| panic!("{e}"))
}

fn parse_err(entries: &str) -> susp_core::scenario::ScenarioError {
    Scenario::parse(&with_study(entries), Some("s.toml")).expect_err("invalid [perturbation]")
}

/// The line of a corners study's first entry.
fn first_entry_line() -> usize {
    base().lines().count() + 4
}

#[test]
fn a_sample_equals_the_single_run_of_its_values_bit_for_bit() {
    let s = study(
        "sampling = \"grid\"\nlevels = 2\ncontroller.c_sky = { min = 1000.0, max = 4000.0 }\n\
         \"road.speed\" = { min = 15.0, max = 25.0 }\nlimits.travel = { min = 0.02, max = 0.1 }\n\
         road.seed = { min = 3, max = 4 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    let names: Vec<&str> = p.params.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "controller.c_sky",
            "road.speed",
            "limits.travel",
            "road.seed"
        ]
    );
    assert_eq!(p.len(), 16);
    let nominal = nominal_metrics(&s).unwrap();
    let opts = SweepOptions {
        jobs: 2,
        keep_samples: true,
        ..SweepOptions::default()
    };
    let report = sweep(&s, &nominal, &opts).unwrap();
    let samples = report.samples.as_ref().unwrap();
    assert_eq!(samples.len(), 16);
    // The results name each sample's values.
    let json = report.to_json();
    assert_eq!(json["samples"][5]["parameters"]["controller.c_sky"], 4000.0);
    assert_eq!(json["parameters"][3]["name"], "road.seed");
    for got in samples.iter().step_by(3) {
        let v: Vec<f64> = got.values.iter().map(|x| x.as_f64().unwrap()).collect();
        assert_eq!(v[3].fract(), 0.0, "an integer key takes whole values");
        // The single run, written by hand as a file would be.
        let alone = Scenario::parse(
            &text(
                &format!("{:?}", v[0]),
                &format!("{:?}", v[1]),
                &format!("{:?}", v[2]),
                &format!("{}", v[3] as i64),
            ),
            None,
        )
        .unwrap();
        let m = engine::run(&alone, &mut [], &mut Hooks::default()).unwrap();
        let x = got.outcome.as_ref().unwrap();
        for (stat, x) in report.stats.iter().zip(x) {
            let y = m.get(stat.name).map_or(f64::NAN, |v| v.as_f64());
            assert_eq!(
                x.to_bits(),
                y.to_bits(),
                "sample {}: {}",
                got.index,
                stat.name
            );
        }
    }
}

#[test]
fn dotted_and_quoted_keys_are_one_entry() {
    let a = study("controller.c_sky = { rel = 0.2 }");
    let b = study("\"controller.c_sky\" = { rel = 0.2 }");
    let c = study("[perturbation.controller]\nc_sky = { rel = 0.2 }");
    assert_eq!(a.perturbation, b.perturbation);
    assert_eq!(a.perturbation, c.perturbation);
    let r = &a.perturbation.as_ref().unwrap().params[0];
    assert_eq!((r.nominal, r.lo, r.hi), (2500.0, 2000.0, 3000.0));
    // A bare name is still a [vehicle] parameter.
    let v = study("ms = { rel = 0.1 }\nvehicle.kt = { rel = 0.1 }");
    let names: Vec<&str> = v
        .perturbation
        .as_ref()
        .unwrap()
        .params
        .iter()
        .map(|r| r.name.as_str())
        .collect();
    assert_eq!(names, ["ms", "vehicle.kt"]);
}

#[test]
fn an_integer_key_draws_whole_values_uniformly() {
    let s = study("sampling = \"monte-carlo\"\nsamples = 400\nroad.seed = { min = 10, max = 13 }");
    let p = s.perturbation.as_ref().unwrap();
    let mut counts = [0; 4];
    for i in 0..p.len() {
        let x = p.sample(i, 0).values[0].as_f64().unwrap();
        assert_eq!(x.fract(), 0.0);
        counts[(x - 10.0) as usize] += 1;
    }
    // 100 expected each; a binomial(400, 1/4) stays within ±35 with overwhelming probability.
    assert!(counts.iter().all(|c| (65..=135).contains(c)), "{counts:?}");
    // The sample's scenario has that seed.
    let (sample, scn) = s.sample_scenario(7).unwrap();
    assert_eq!(StudyValue::Number(scn.road_seed() as f64), sample.values[0]);
}

#[test]
fn dotted_keys_are_validated_like_their_table() {
    let line = first_entry_line();
    // Out of the key's own range: the range is named, at the entry's line.
    let e = parse_err("controller.c_sky = { min = -5.0, max = 100.0 }");
    assert_eq!(
        (e.line, e.key.as_str()),
        (line, "perturbation.controller.c_sky.min"),
        "{e}"
    );
    assert!(
        e.message.contains("physical range of `c_sky`") && e.message.contains("a number in [0,"),
        "{e}"
    );
    let e = parse_err("limits.travel = { rel = 2.0 }");
    assert!(e.message.contains("physical range of `travel`"), "{e}");
    // A misspelt key, a table a study cannot vary, a key of another kind, a choice.
    let e = parse_err("controller.c_skyy = { rel = 0.1 }");
    assert_eq!(e.line, line);
    assert_eq!(
        e.help.as_deref(),
        Some("did you mean `controller.c_sky`?"),
        "{e}"
    );
    let e = parse_err("sim.dt = { rel = 0.1 }");
    assert!(
        e.message
            .contains("a study varies keys of [vehicle], [road], [controller], [limits]"),
        "{e}"
    );
    let e = parse_err("controller.w_accel = { rel = 0.1 }");
    assert!(
        e.message
            .contains("not a key of this scenario's [controller]"),
        "{e}"
    );
    let e = parse_err("road.class = { rel = 0.1 }");
    assert_eq!(e.key, "perturbation.road.class.rel", "{e}");
    assert!(e.message.contains("`class` is a choice key"), "{e}");
    // A key twice, a seed varied two ways.
    let e = parse_err("ms = { rel = 0.1 }\nvehicle.ms = { rel = 0.2 }");
    assert_eq!(
        (e.line, e.message.contains("varied twice")),
        (line + 1, true),
        "{e}"
    );
    let e = parse_err("road_seeds = 2\nroad.seed = { min = 1, max = 3 }");
    assert!(e.message.contains("both vary the road's seed"), "{e}");
    // A key without a value to vary around.
    let no_limit = base().replace("[limits]\ntravel = 0.08\n", "");
    let e = Scenario::parse(
        &format!(
            "{no_limit}\n[perturbation]\nsampling = \"grid\"\nlimits.travel = {{ min = 0.05, max = 0.1 }}"
        ),
        None,
    )
    .unwrap_err();
    assert!(e.message.contains("has no value in this scenario"), "{e}");
}

/// The single run of the base with `class` and `c_sky` written by hand, as a file would be.
fn single_run(class: &str, c_sky: f64) -> susp_core::metrics::MetricSet {
    let text = text(&format!("{c_sky:?}"), "20.0", "0.08", "1")
        .replace("class = \"C\"", &format!("class = \"{class}\""));
    let alone = Scenario::parse(&text, None).unwrap();
    engine::run(&alone, &mut [], &mut Hooks::default()).unwrap()
}

#[test]
fn a_choice_key_is_crossed_in_a_grid_and_each_sample_is_its_single_run() {
    let s = study(
        "sampling = \"grid\"\nlevels = 2\nroad.class = { values = [\"B\", \"D\", \"A\"] }\n\
         controller.c_sky = { min = 1000.0, max = 4000.0 }",
    );
    let p = s.perturbation.as_ref().unwrap();
    // Three options (the table's levels do not apply) × two levels, the first entry fastest.
    assert_eq!(p.len(), 6);
    let want = [
        ("B", 1000.0),
        ("D", 1000.0),
        ("A", 1000.0),
        ("B", 4000.0),
        ("D", 4000.0),
        ("A", 4000.0),
    ];
    for (i, (class, c_sky)) in want.iter().enumerate() {
        let v = p.sample(i, 0).values;
        assert_eq!(
            v,
            [StudyValue::Choice(class), StudyValue::Number(*c_sky)],
            "sample {i}"
        );
    }
    let nominal = nominal_metrics(&s).unwrap();
    let opts = SweepOptions {
        jobs: 2,
        keep_samples: true,
        ..SweepOptions::default()
    };
    let report = sweep(&s, &nominal, &opts).unwrap();
    let json = report.to_json();
    assert_eq!(json["samples"][4]["parameters"]["road.class"], "D");
    assert_eq!(json["parameters"][0]["nominal"], "C");
    assert_eq!(
        json["parameters"][0]["values"],
        serde_json::json!(["B", "D", "A"])
    );
    for got in report.samples.as_ref().unwrap() {
        let (class, c_sky) = want[got.index];
        let m = single_run(class, c_sky);
        for (stat, x) in report.stats.iter().zip(got.outcome.as_ref().unwrap()) {
            let y = m.get(stat.name).map_or(f64::NAN, |v| v.as_f64());
            assert_eq!(
                x.to_bits(),
                y.to_bits(),
                "sample {}: {}",
                got.index,
                stat.name
            );
        }
    }
    // The classes differ: a rougher road shakes the body more.
    let accel = |i: usize| {
        json["samples"][i]["metrics"]["sprung_accel_rms"]
            .as_f64()
            .unwrap()
    };
    assert!(accel(2) < accel(0) && accel(0) < accel(1));
}

#[test]
fn a_choice_key_is_drawn_uniformly_and_deterministically() {
    let entries = "sampling = \"monte-carlo\"\nsamples = 800\nseed = 3\n\
                   road.class = { values = [\"A\", \"B\", \"C\", \"D\"] }\n\
                   controller.c_sky = { min = 1000.0, max = 4000.0 }";
    let s = study(entries);
    let p = s.perturbation.as_ref().unwrap();
    let mut counts = [0; 4];
    for i in 0..p.len() {
        let v = p.sample(i, 0).values;
        let class = v[0].as_choice().unwrap();
        counts[(class.as_bytes()[0] - b'A') as usize] += 1;
        // A function of (seed, index) alone.
        assert_eq!(v, study(entries).perturbation.unwrap().sample(i, 0).values);
    }
    // 200 expected each; a binomial(800, 1/4) stays within ±60 with overwhelming probability.
    assert!(counts.iter().all(|c| (140..=260).contains(c)), "{counts:?}");
    // The same study on 1 and 3 threads: the same samples, bit for bit.
    let short = study(&entries.replace("samples = 800", "samples = 6"));
    let nominal = nominal_metrics(&short).unwrap();
    let on = |jobs| {
        let opts = SweepOptions {
            jobs,
            keep_samples: true,
            ..SweepOptions::default()
        };
        sweep(&short, &nominal, &opts).unwrap().to_json()
    };
    assert_eq!(on(1), on(3));
    // Corners take two options: the first as the lower corner, the second as the upper.
    let c = study("road.class = { values = [\"B\", \"E\"] }");
    let p = c.perturbation.as_ref().unwrap();
    let first: Vec<StudyValue> = (0..3).map(|i| p.sample(i, 0).values[0]).collect();
    assert_eq!(
        first,
        ["C", "B", "E"].map(StudyValue::Choice),
        "nominal, lower, upper"
    );
}

#[test]
fn a_choice_key_is_validated_like_its_table() {
    let line = first_entry_line();
    // An option the key does not have: at its own position, with the options it has.
    let e = parse_err("road.class = { values = [\"B\", \"Z\"] }");
    assert_eq!(e.file.as_deref(), Some("s.toml"));
    assert_eq!(
        (e.line, e.key.as_str()),
        (line, "perturbation.road.class.values[1]"),
        "{e}"
    );
    assert!(
        e.message.contains("\"Z\"")
            && e.message
                .contains("one of \"A\", \"B\", \"C\", \"D\", \"E\", \"F\", \"G\", \"H\""),
        "{e}"
    );
    let e = parse_err("road.class = { values = [\"c\"] }");
    assert_eq!(e.help.as_deref(), Some("did you mean \"C\"?"), "{e}");
    // Each entry: the key it is reported at and what the message says.
    let class = "perturbation.road.class";
    for (entry, key, says) in [
        (
            "road.class = { values = [\"B\", \"B\"] }",
            &*format!("{class}.values[1]"),
            "listed twice",
        ),
        (
            "road.class = { values = [] }",
            &format!("{class}.values"),
            "a list of 1 to 1000 distinct strings",
        ),
        (
            "road.class = { values = [\"B\", 3] }",
            &format!("{class}.values"),
            "got integer 3",
        ),
        // No options, a numeric range key on a choice, options on a number.
        (
            "road.class = { }",
            &format!("{class}.values"),
            "list the options to study in `values`",
        ),
        (
            "road.class = { values = [\"B\"], dist = \"normal\" }",
            &format!("{class}.dist"),
            "is a choice key",
        ),
        (
            "road.speed = { values = [\"B\"] }",
            "perturbation.road.speed.values",
            "`values` lists the options of a choice key",
        ),
        // Corners take two options; a kind is not studied (another kind takes other keys).
        (
            "road.class = { values = [\"A\", \"B\", \"C\"] }",
            &format!("{class}.values"),
            "takes two options",
        ),
        (
            "controller.kind = { values = [\"passive\"] }",
            "perturbation.controller.kind",
            "a study cannot vary it",
        ),
    ] {
        let e = parse_err(entry);
        assert_eq!(e.key, key, "{e}");
        assert!(e.message.contains(says), "{entry}: {e}");
    }
}
