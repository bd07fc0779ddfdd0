//! `[road] kind = "profile"` (measured roads from CSV and OpenCRG files) and `kind = "bump"` on
//! the multi-corner models, against independent truths: the same road in two file formats runs
//! bit for bit alike; an ISO 8608 realisation written to CSV reproduces the generated road's
//! metrics with the second-order convergence of linear interpolation; a speed-based bump is the
//! hand-written axle bumps it stands for; malformed files are reported at their line and column.

use crate::common::metric;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use susp_core::engine::{self, Hooks};
use susp_core::metrics::MetricSet;
use susp_core::plant::full_car::IFAC_2008;
use susp_core::plant::half_car::IFAC_2008_HALF;
use susp_core::scenario::{LoadError, Scenario, ScenarioError};

/// A fresh directory for one test's files.
fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("susp-road-profile-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).expect("write test file");
}

/// A scenario of `model` (with `vehicle` extra keys) on `road`, `duration` s at dt = 1 ms.
fn scenario(model: &str, vehicle: &str, road: &str, duration: f64) -> String {
    format!(
        "name = \"profile\"\n[sim]\nduration = {duration}\ndt = 1e-3\nlog_rate = 100.0\n\
         [vehicle]\nmodel = \"{model}\"\ntyre_contact = \"bilateral\"\n{vehicle}\n\
         [road]\n{road}\n[controller]\nkind = \"passive\"\n"
    )
}

fn load(d: &Path, text: &str) -> Result<Scenario, ScenarioError> {
    let path = d.join("scenario.toml");
    write(&path, text);
    Scenario::from_file(&path).map_err(|e| match e {
        LoadError::Scenario(e) => *e,
        LoadError::Io(p, e) => panic!("{p}: {e}"),
    })
}

fn run(d: &Path, text: &str) -> MetricSet {
    let scn = load(d, text).unwrap_or_else(|e| panic!("{e}"));
    engine::run(&scn, &mut [], &mut Hooks::default()).expect("run")
}

/// A smooth test road, m: two waves, 3 m and 0.7 m long.
fn wave(x: f64, phase: f64) -> f64 {
    0.01 * (std::f64::consts::TAU * x / 3.0 + phase).sin()
        + 0.004 * (std::f64::consts::TAU * x / 0.7 + 2.0 * phase).sin()
}

/// An OpenCRG text grid (LDFI: 20-character numbers, 4 a record) of `rows` cross sections
/// `inc` m apart, with a heading and a banking channel and the long sections at `v`.
fn crg(
    inc: f64,
    rows: usize,
    v: &[f64],
    banking: impl Fn(usize) -> f64,
    z: impl Fn(usize, usize) -> String,
) -> String {
    let mut s = String::from(
        "$CT\ntest grid written by road_profile.rs\n$!*****\n$ROAD_CRG ! road parameters\n",
    );
    writeln!(
        s,
        "REFERENCE_LINE_START_U = 0.0\nREFERENCE_LINE_INCREMENT = {inc}"
    )
    .unwrap();
    writeln!(
        s,
        "REFERENCE_LINE_END_U = {}\nREFERENCE_LINE_START_PHI = 0.0\nREFERENCE_LINE_END_PHI = 0.0",
        (rows - 1) as f64 * inc
    )
    .unwrap();
    s.push_str("$KD_DEFINITION\n#:LDFI\nU:reference line u,m,0,1\nD:reference line phi,rad\nD:reference line banking,m/m\n");
    for x in v {
        writeln!(s, "D:long section at v = {x},m").unwrap();
    }
    s.push_str("$!*****\n* data\n$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80\n");
    for k in 0..rows {
        let mut fields = vec![
            if k == 0 {
                "**unused**".to_owned()
            } else {
                format!("{:.12e}", 0.0)
            },
            format!("{:.12e}", banking(k)),
        ];
        fields.extend((0..v.len()).map(|j| z(k, j)));
        for record in fields.chunks(4) {
            let line: String = record.iter().map(|f| format!("{f:>20}")).collect();
            s.push_str(&line);
            s.push('\n');
        }
    }
    s
}

/// 13 significant digits: the text both files hold, so both read the same doubles.
fn num(x: f64) -> String {
    format!("{x:.12e}")
}

#[test]
fn csv_and_opencrg_of_the_same_road_give_the_same_metrics() {
    let d = dir("formats");
    let (inc, rows) = (0.05, 1201); // 60 m
    let x = |k: usize| k as f64 * inc;
    let mut one = String::from("# distance (m), height (m)\ndistance,height\n");
    let mut two = String::from("distance,left,right\n");
    for k in 0..rows {
        writeln!(one, "{},{}", x(k), num(wave(x(k), 0.0))).unwrap();
        writeln!(
            two,
            "{},{},{}",
            x(k),
            num(wave(x(k), 0.0)),
            num(wave(x(k), 1.0))
        )
        .unwrap();
    }
    write(&d.join("one.csv"), &one);
    write(&d.join("two.csv"), &two);
    // Quarter car on the long section at v = 0; the neighbours differ, so a wrong section or
    // blend would show.
    let grid = crg(
        inc,
        rows,
        &[-1.0, 0.0, 1.0],
        |_| 0.25,
        |k, j| num(wave(x(k), 0.0) + [0.02, 0.0, -0.03][j]),
    );
    write(&d.join("one.crg"), &grid);
    let road = |file: &str| format!("kind = \"profile\"\nfile = \"{file}\"\nspeed = 10.0");
    let q = |file: &str| run(&d, &scenario("quarter-car", "", &road(file), 5.0));
    let from_csv = q("one.csv");
    assert_eq!(from_csv.as_slice(), q("one.crg").as_slice());
    assert!(
        metric(&from_csv, "sprung_accel_rms") > 0.01,
        "the road moves the car"
    );

    // Banking: two level long sections at v = 0 and 1 m, the road made by the cross slope b
    // under a wheel at v = 0.5 m: z = 0 + b · 0.5, exactly half the double read from the file.
    let bank = |k: usize| num(2.0 * wave(x(k), 0.0)).parse::<f64>().unwrap();
    let banked = crg(inc, rows, &[0.0, 1.0], bank, |_, _| num(0.0));
    write(&d.join("banked.crg"), &banked);
    let mut half = String::from("distance,height\n");
    for k in 0..rows {
        writeln!(half, "{},{}", x(k), 0.5 * bank(k)).unwrap();
    }
    write(&d.join("half.csv"), &half);
    let on_bank = format!("{}\noffset = 0.5", road("banked.crg"));
    let on_bank = run(&d, &scenario("quarter-car", "", &on_bank, 5.0));
    assert_eq!(q("half.csv").as_slice(), on_bank.as_slice());

    // Full car: the left wheels run d = 2 m left of the CG, the right ones c = 1 m right of it.
    assert_eq!((IFAC_2008.c, IFAC_2008.d), (1.0, 2.0));
    let full = crg(
        inc,
        rows,
        &[-1.0, 0.0, 2.0],
        |_| 0.0,
        |k, j| match j {
            0 => num(wave(x(k), 1.0)),
            1 => num(0.05),
            _ => num(wave(x(k), 0.0)),
        },
    );
    write(&d.join("full.crg"), &full);
    let f = |file: &str| run(&d, &scenario("full-car", "", &road(file), 3.0));
    let from_csv = f("two.csv");
    assert_eq!(from_csv.as_slice(), f("full.crg").as_slice());
    // The right track is read: on the left one alone the car moves otherwise.
    assert_ne!(from_csv.as_slice(), f("one.csv").as_slice());
}

/// The ISO 8608 road (class C, harmonic) sampled every `h` m and written to CSV, and the
/// generated road itself, under the passive Alleyne–Hedrick quarter car. That car has no tyre
/// damping (b_t = 0), so only the road height enters: linear interpolation's height error is at
/// most h² max|z''| / 8, second order in h, and so is the response's (the plant is linear with a
/// bilateral tyre). The test checks the bound at the midpoints of the samples, where linear
/// interpolation is worst, and the order: halving h divides every RMS metric's difference to
/// the generated road by about 4 (a first-order error would give 2).
#[test]
fn iso8608_written_to_csv_reads_back_to_interpolation_error() {
    let d = dir("iso");
    // 17.3 m/s: RK4 samples the road every dt / 2 = 0.5 ms, 8.65 mm apart, out of step with
    // the samples (at 20 m/s, 10 mm apart, the 10 mm profile would be read at its samples
    // only, exactly).
    let (speed, duration) = (17.3, 4.0);
    let iso = format!("kind = \"iso8608\"\nclass = \"C\"\nspeed = {speed}\nseed = 3");
    let table: toml::Table = iso.parse().unwrap();
    let spec = engine::road_from_table(&table, None).expect("iso road");
    let generated = run(&d, &scenario("quarter-car", "", &iso, duration));
    let names = ["sprung_accel_rms", "susp_travel_rms", "tyre_deflection_rms"];
    let mut diffs = Vec::new();
    for (i, h) in [0.02, 0.01].into_iter().enumerate() {
        let n = (speed * duration / h) as usize + 2;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
        let t: Vec<f64> = x.iter().map(|x| x / speed).collect();
        let (z, _) = engine::sample_road(&spec, &t, &mut Hooks::default()).unwrap();
        let mut csv = String::from("distance,height\n");
        for (x, z) in x.iter().zip(&z) {
            writeln!(csv, "{x},{z}").unwrap();
        }
        let file = format!("iso-{i}.csv");
        write(&d.join(&file), &csv);
        // max|z''| from the second differences, and the height error at the midpoints.
        let m2 = z
            .windows(3)
            .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
            .fold(0.0, f64::max)
            / (h * h);
        let bound = h * h * m2 / 8.0;
        let mid: Vec<f64> = t.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let (zm, _) = engine::sample_road(&spec, &mid, &mut Hooks::default()).unwrap();
        // The profile road read from the file, sampled there (an absolute path: no scenario).
        let path = d.join(&file);
        let read: toml::Table = format!(
            "kind = \"profile\"\nfile = {:?}\nspeed = {speed}",
            path.to_str().unwrap()
        )
        .parse()
        .unwrap();
        let read = engine::road_from_table(&read, None).expect("profile road");
        let (zi, _) = engine::sample_road(&read, &mid, &mut Hooks::default()).unwrap();
        let worst = zm
            .iter()
            .zip(&zi)
            .map(|(zm, zi)| (zm - zi).abs())
            .fold(0.0, f64::max);
        // 5 % over the bound: max|z''| is itself estimated from the samples.
        assert!(
            worst <= 1.05 * bound,
            "h = {h}: error {worst:e} m > bound {bound:e} m"
        );
        assert!(
            worst > 0.3 * bound,
            "h = {h}: the bound {bound:e} m is not tight ({worst:e} m)"
        );
        let road = format!("kind = \"profile\"\nfile = \"{file}\"\nspeed = {speed}");
        let read_back = run(&d, &scenario("quarter-car", "", &road, duration));
        diffs.push(names.map(|m| {
            let (a, b) = (metric(&generated, m), metric(&read_back, m));
            (b - a).abs() / a
        }));
    }
    eprintln!("relative metric differences at h = 0.02, 0.01 m: {diffs:?}");
    for (k, m) in names.iter().enumerate() {
        let (coarse, fine) = (diffs[0][k], diffs[1][k]);
        assert!(
            fine < 2e-3,
            "{m}: {fine:e} relative difference at h = 0.01 m"
        );
        let ratio = coarse / fine;
        assert!(
            (3.0..5.5).contains(&ratio),
            "{m}: halving h divided the difference by {ratio} ({coarse:e} → {fine:e})"
        );
    }
}

/// `kind = "bump"` with a length and a speed on a multi-corner model is the axle bumps of half
/// its height, under the rear axle one wheelbase later: written out by hand with the same
/// doubles (shortest round-trip decimals), the two scenarios run bit for bit alike.
#[test]
fn speed_bump_on_multi_corner_models_equals_hand_written_axle_bumps() {
    let d = dir("bump");
    let (height, length, speed, start) = (0.08, 0.6, 8.0, 0.5);
    let bump = format!(
        "kind = \"bump\"\nheight = {height}\nlength = {length}\nspeed = {speed}\nstart = {start}"
    );
    for (model, wheelbase) in [
        ("full-car", IFAC_2008.a + IFAC_2008.b),
        ("half-car", IFAC_2008_HALF.a + IFAC_2008_HALF.b),
    ] {
        let by_hand = format!(
            "kind = \"axle-bumps\"\namplitude = {}\nduration = {}\nfront_start = {start}\nrear_start = {}",
            height / 2.0,
            length / speed,
            start + wheelbase / speed
        );
        let a = run(&d, &scenario(model, "", &bump, 1.5));
        let b = run(&d, &scenario(model, "", &by_hand, 1.5));
        assert_eq!(a.as_slice(), b.as_slice(), "{model}");
        assert!(metric(&a, "sprung_accel_rms") > 0.0);
    }
    // A duration alone gives no rear-axle delay.
    let e = load(
        &d,
        &scenario(
            "full-car",
            "",
            "kind = \"bump\"\nheight = 0.05\nduration = 0.1",
            1.0,
        ),
    )
    .unwrap_err();
    assert_eq!(e.key, "road.duration", "{e}");
    assert!(e.message.contains("wheelbase / speed"), "{e}");
}

/// 1-based (line, column) of `needle` in `text`.
fn pos(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the file"));
    let before = &text[..at];
    (
        before.matches('\n').count() + 1,
        before.rsplit('\n').next().unwrap().chars().count() + 1,
    )
}

/// The error of a quarter car (or `model`) on profile `name` holding `text`, expected in that
/// file at `needle`, with `words` in the message.
fn bad_file(d: &Path, model: &str, name: &str, text: &str, needle: &str, words: &str) {
    write(&d.join(name), text);
    let road = format!("kind = \"profile\"\nfile = \"{name}\"\nspeed = 1.0");
    let e = load(d, &scenario(model, "", &road, 1.0)).expect_err(name);
    assert_eq!(
        e.file.as_deref(),
        Some(d.join(name).to_str().unwrap()),
        "{e}"
    );
    assert_eq!((e.line, e.column), pos(text, needle), "{name}: {e}");
    assert!(e.message.contains(words), "{name}: {e}");
}

#[test]
fn malformed_profiles_are_reported_at_their_line_and_column() {
    let d = dir("errors");
    let q = "quarter-car";
    let ok = "distance,height\n0,0\n1,0\n2,0.01\n";
    bad_file(
        &d,
        q,
        "word.csv",
        "distance,height\n0,0\n1, abc\n2,0\n",
        "abc",
        "is not a number",
    );
    bad_file(
        &d,
        q,
        "inf.csv",
        "distance,height\n0,0\n1,inf\n2,0\n",
        "inf",
        "not finite",
    );
    bad_file(
        &d,
        q,
        "huge.csv",
        "distance,height\n0,0\n1e999,0\n",
        "1e999",
        "not finite",
    );
    bad_file(
        &d,
        q,
        "order.csv",
        "distance,height\n0,0\n2,0\n1.5,0\n3,0\n",
        "1.5",
        "increase strictly",
    );
    bad_file(
        &d,
        q,
        "equal.csv",
        "distance,height\n0,0\n1,0\n1,0.01\n",
        "1,0.01",
        "increase strictly",
    );
    bad_file(
        &d,
        q,
        "fields.csv",
        "distance,height\n0,0\n1,0,7\n",
        "7",
        "names 2",
    );
    bad_file(
        &d,
        q,
        "header.csv",
        "# measured\nx,z\n0,0\n",
        "x,z",
        "expected `distance,height`",
    );
    bad_file(
        &d,
        q,
        "tracks.csv",
        "distance,left,right\n0,0,0\n1,0,0\n",
        "distance,left",
        "needs model \"full-car\"",
    );
    bad_file(
        &d,
        "full-car",
        "short.csv",
        "distance,height\n0,0\n",
        "distance",
        "at least 2",
    );

    // The run is longer than the profile: said in the scenario, with both lengths.
    write(&d.join("ok.csv"), ok);
    let road = "kind = \"profile\"\nfile = \"ok.csv\"\nspeed = 1.5";
    let text = scenario(q, "", road, 2.0);
    let e = load(&d, &text).unwrap_err();
    assert_eq!(
        (e.key.as_str(), e.line),
        ("road.file", pos(&text, "\"ok.csv\"").0),
        "{e}"
    );
    assert!(
        e.message.contains("is 2 m long") && e.message.contains("needs 3 m"),
        "{e}"
    );
    assert!(
        e.help.as_deref().unwrap_or("").contains("at most 1.3333"),
        "{e}"
    );
    // Starting later shortens what is left.
    let e = load(
        &d,
        &scenario(
            q,
            "",
            "kind = \"profile\"\nfile = \"ok.csv\"\nspeed = 1.0\nstart = 1.5",
            1.0,
        ),
    )
    .unwrap_err();
    assert!(e.message.contains("reaches 2.5 m"), "{e}");
    // A missing file is an error at `file`; so is a format that is neither CSV nor CRG.
    for (file, words) in [
        ("absent.csv", "cannot read the road profile"),
        ("road.txt", "neither a .csv nor a .crg"),
    ] {
        let text = scenario(
            q,
            "",
            &format!("kind = \"profile\"\nfile = \"{file}\"\nspeed = 1.0"),
            1.0,
        );
        let e = load(&d, &text).unwrap_err();
        assert_eq!(
            (e.key.as_str(), e.line),
            ("road.file", pos(&text, file).0),
            "{e}"
        );
        assert!(e.message.contains(words), "{e}");
    }
    // The scenario files' size bound holds (a sparse file: nothing is written).
    let big = std::fs::File::create(d.join("big.csv")).unwrap();
    big.set_len(17 * 1024 * 1024).unwrap();
    let e = load(
        &d,
        &scenario(
            q,
            "",
            "kind = \"profile\"\nfile = \"big.csv\"\nspeed = 1.0",
            1.0,
        ),
    )
    .unwrap_err();
    assert!(
        e.message
            .contains("a road profile file may have at most 16777216 bytes"),
        "{e}"
    );

    // OpenCRG: a curved or sloped reference line is refused where it shows; banking is read
    // (the test above); binary formats are refused; a missing value under a wheel is refused.
    let grid = |phi: &str, extra: &str, z1: &str| {
        format!(
            "$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1.0\n$KD_DEFINITION\n#:LRFI\nD:reference line phi,rad\n{extra}D:long section at v = 0.0,m\nD:long section at v = 1.0,m\n$$$$\n 0.0000000 0.0000000 0.0000000\n {phi} 0.0000000 0.0000000\n 0.0000000 0.0000000 0.0000000\n 0.0000000 {z1} 0.0000000\n"
        )
    };
    bad_file(
        &d,
        q,
        "curved.crg",
        &grid("0.1000000", "", "0.0000000"),
        "0.1000000",
        "turns",
    );
    let sloped = "$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1.0\n$KD_DEFINITION\n#:LRFI\nD:reference line slope,m/m\nD:long section at v = 0.0,m\n$$$$\n 0.0000000 0.0000000\n 0.0500000 0.0000000\n";
    bad_file(&d, q, "sloped.crg", sloped, "0.0500000", "sloped");
    bad_file(
        &d,
        q,
        "gap.crg",
        &grid("0.0000000", "", "*missing*"),
        "*missing*",
        "missing value",
    );
    bad_file(
        &d,
        q,
        "nan.crg",
        &grid("0.0000000", "", "     -inf"),
        "-inf",
        "not finite",
    );
    let binary = grid("0.0000000", "", "0.0000000").replace("#:LRFI", "#:KRBI");
    bad_file(&d, q, "binary.crg", &binary, "#:KRBI", "binary format KRBI");
    let curved_ends = grid("0.0000000", "", "0.0000000").replace(
        "REFERENCE_LINE_INCREMENT = 1.0\n",
        "REFERENCE_LINE_INCREMENT = 1.0\nREFERENCE_LINE_START_PHI = 0.0\nREFERENCE_LINE_END_PHI = 0.5\n",
    );
    bad_file(
        &d,
        q,
        "arc.crg",
        &curved_ends,
        "REFERENCE_LINE_END_PHI",
        "turns",
    );
    let friction = grid("0.0000000", "D:friction,-\n", "0.0000000");
    bad_file(
        &d,
        q,
        "friction.crg",
        &friction,
        "D:friction",
        "not one susp reads",
    );
    // `offset` is for OpenCRG grids; a CSV names its tracks (0, the default, is accepted). A
    // wheel track off the grid is an error at `offset` too.
    write(&d.join("narrow.crg"), &grid("0.0000000", "", "0.0000000"));
    let at_offset = |file: &str, offset: &str| {
        let road = format!("kind = \"profile\"\nfile = \"{file}\"\nspeed = 1.0\noffset = {offset}");
        let text = scenario(q, "", &road, 1.0);
        let e = load(&d, &text).unwrap_err();
        assert_eq!(
            (e.key.as_str(), e.line),
            ("road.offset", pos(&text, offset).0),
            "{e}"
        );
        e
    };
    at_offset("ok.csv", "0.5");
    let e = at_offset("narrow.crg", "1.5");
    let zero = "kind = \"profile\"\nfile = \"ok.csv\"\nspeed = 1.0\noffset = 0.0";
    load(&d, &scenario(q, "", zero, 1.0)).expect("offset 0");
    assert!(e.message.contains("v = 0 m to 1 m"), "{e}");
}
