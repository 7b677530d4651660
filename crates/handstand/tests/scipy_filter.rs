//! The zero-lag Butterworth against scipy's `butter` + `filtfilt(padtype="odd")`, on the
//! fixture written by `tools/make_filter_fixture.py`.

use handstand::filter::{pad_length, zero_lag_low_pass, Biquad};

struct Config {
    fs: f64,
    fc: f64,
    pad: usize,
    b: Vec<f64>,
    a: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
}

fn list(s: &str, key: &str) -> Vec<f64> {
    let start = s.find(key).expect(key) + key.len();
    let end = start + s[start..].find(']').unwrap();
    s[start..end]
        .split(',')
        .map(|v| v.trim().parse().unwrap())
        .collect()
}

fn configs() -> Vec<Config> {
    let text = include_str!("fixtures/scipy_filtfilt.csv");
    let mut out: Vec<Config> = Vec::new();
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("# config ") {
            let field = |k: &str| {
                rest.split_whitespace()
                    .find_map(|w| w.strip_prefix(k))
                    .unwrap()
                    .to_string()
            };
            out.push(Config {
                fs: field("fs=").parse().unwrap(),
                fc: field("fc=").parse().unwrap(),
                pad: field("padlen=").parse().unwrap(),
                b: list(rest, "b=["),
                a: list(rest, "a=["),
                x: vec![],
                y: vec![],
            });
        } else if !line.starts_with('#') && !line.starts_with("config") {
            let v: Vec<&str> = line.split(',').collect();
            let c = &mut out[v[0].parse::<usize>().unwrap()];
            c.x.push(v[5].parse().unwrap());
            c.y.push(v[6].parse().unwrap());
        }
    }
    out
}

#[test]
fn design_matches_scipy_butter() {
    // Same closed form evaluated in a different order: agreement to 1e-12 of the coefficient
    // scale, a few hundred ulps.
    for c in configs() {
        let f = Biquad::winter_dual_pass(c.fc, c.fs).unwrap();
        for (ours, theirs) in f.b.iter().chain(&f.a).zip(c.b.iter().chain(&c.a[1..])) {
            assert!(
                (ours - theirs).abs() < 1e-12 * theirs.abs().max(1.0),
                "fs {} fc {}: {ours} vs {theirs}",
                c.fs,
                c.fc
            );
        }
        assert_eq!(pad_length(c.x.len(), c.fc, c.fs), c.pad);
    }
}

#[test]
fn filtfilt_matches_scipy() {
    // Both run the same recursion in f64; differences come from rounding in the coefficients
    // and the order of operations, amplified by the filter's slowest pole (0.99 at 1 kHz,
    // 2 Hz): the largest seen is 4e-13, so 1e-11 bounds them; a wrong padding, initial state or
    // cutoff shows up as 1e-4 or more.
    for c in configs() {
        let y = zero_lag_low_pass(&c.x, c.fc, c.fs).unwrap();
        let worst = y
            .iter()
            .zip(&c.y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-11,
            "fs {} fc {}: largest difference {worst}",
            c.fs,
            c.fc
        );
    }
}
