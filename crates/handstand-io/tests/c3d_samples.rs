//! The C3D reader on the public sample files in shared/data/c3d (read in place, never
//! copied): every file reads, and the six byte-order and number-format variants of one
//! recording give the same coordinates.

#[path = "../../../tests/support/shared_data.rs"]
mod shared_data;

use handstand_io::formats::c3d::{parse, to_markers, C3d, Processor};
use shared_data::shared_data;

/// A sample file, parsed; None (said on the terminal) without shared/ beside the clone.
fn read(rel: &str) -> Option<C3d> {
    let p = shared_data(&format!("c3d/{rel}"))?;
    let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    Some(parse(std::path::Path::new("t.c3d"), &bytes).unwrap_or_else(|e| panic!("{rel}: {e}")))
}

#[test]
fn every_sample_file_reads() {
    for dir in ["sample_01", "sample_02", "sample_16"] {
        let Some(folder) = shared_data(&format!("c3d/{dir}")) else {
            return;
        };
        let mut n = 0;
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("c3d"))
            {
                let c = parse(
                    std::path::Path::new("t.c3d"),
                    &std::fs::read(&path).unwrap(),
                )
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                assert!(
                    !c.coords.is_empty() && c.rate_hz > 0.0,
                    "{}",
                    path.display()
                );
                n += 1;
            }
        }
        assert!(n >= 3, "{dir}: {n} files");
    }
}

/// Largest coordinate difference between two readings, over the points valid in both;
/// and whether validity agrees everywhere.
fn compare(a: &C3d, b: &C3d) -> (f64, bool) {
    let mut worst: f64 = 0.0;
    let mut same_valid = true;
    for (fa, fb) in a
        .coords
        .iter()
        .zip(&b.coords)
        .zip(a.valid.iter().zip(&b.valid))
        .map(|((ca, cb), (va, vb))| ((ca, va), (cb, vb)))
    {
        for p in 0..fa.0.len() {
            same_valid &= fa.1[p] == fb.1[p];
            if fa.1[p] && fb.1[p] {
                for k in 0..3 {
                    worst = worst.max((fa.0[p][k] - fb.0[p][k]).abs());
                }
            }
        }
    }
    (worst, same_valid)
}

fn variants_agree(files: [&str; 6]) {
    let Some(all) = files.iter().map(|f| read(f)).collect::<Option<Vec<C3d>>>() else {
        return;
    };
    let processors: Vec<Processor> = all.iter().map(|c| c.processor).collect();
    assert!(
        processors.contains(&Processor::Intel)
            && processors.contains(&Processor::Dec)
            && processors.contains(&Processor::Mips)
    );
    assert!(all.iter().any(|c| c.float_data) && all.iter().any(|c| !c.float_data));
    let first = &all[0];
    for (c, f) in all.iter().zip(files) {
        assert_eq!(c.coords.len(), first.coords.len(), "{f}: frames");
        assert_eq!(c.coords[0].len(), first.coords[0].len(), "{f}: points");
        assert_eq!(c.labels, first.labels, "{f}: labels");
        assert_eq!(c.units, first.units, "{f}: units");
        assert_eq!(c.rate_hz, first.rate_hz, "{f}: rate");
        assert!(
            (c.scale.abs() - first.scale.abs()).abs() < 1e-9,
            "{f}: scale"
        );
        let (_, same_valid) = compare(first, c);
        assert!(same_valid, "{f}: validity differs");
    }
    // Files of one kind agree to the bit whatever the byte order, except sample_02's
    // dec_int.c3d: written an hour before the other five (its readme lists 02:11 against
    // 03:16), it holds 58 of its 3204 point samples one integer step away from pc_int and
    // sgi_int. Between the kinds: integer files store round(x / scale), so a coordinate may
    // differ by up to one step of the scale (the writer rounded some values the other way),
    // plus float32 rounding of ~1e-7 relative.
    let step = first.scale.abs();
    for kind in [false, true] {
        let group: Vec<(&C3d, &str)> = all
            .iter()
            .zip(files)
            .filter(|(c, _)| c.float_data == kind)
            .collect();
        for (c, f) in &group[1..] {
            let (worst, _) = compare(group[0].0, c);
            if *f == "sample_02/dec_int.c3d" {
                assert!(
                    worst <= step * 1.001,
                    "{f} differs from {} by {worst}",
                    group[0].1
                );
            } else {
                assert_eq!(worst, 0.0, "{f} differs from {} by {worst}", group[0].1);
            }
        }
    }
    let (int, real) = (
        all.iter().find(|c| !c.float_data).unwrap(),
        all.iter().find(|c| c.float_data).unwrap(),
    );
    let (worst, _) = compare(int, real);
    assert!(
        worst <= step * 1.001,
        "integer and floating-point files differ by {worst}, more than one scale step {step}"
    );
}

#[test]
fn sample_01_variants_are_identical() {
    variants_agree([
        "sample_01/Eb015pi.c3d",
        "sample_01/Eb015pr.c3d",
        "sample_01/Eb015si.c3d",
        "sample_01/Eb015sr.c3d",
        "sample_01/Eb015vi.c3d",
        "sample_01/Eb015vr.c3d",
    ]);
}

#[test]
fn sample_02_variants_are_identical() {
    variants_agree([
        "sample_02/pc_int.c3d",
        "sample_02/pc_real.c3d",
        "sample_02/sgi_int.c3d",
        "sample_02/sgi_real.c3d",
        "sample_02/dec_int.c3d",
        "sample_02/dec_real.c3d",
    ]);
}

#[test]
fn simi_giant_swing_quirks_are_reported() {
    let Some(c) = read("sample_16/giant.c3d") else {
        return;
    };
    assert_eq!(
        (
            c.coords.len(),
            c.coords[0].len(),
            c.rate_hz,
            c.units.as_deref()
        ),
        (355, 29, 50.0, None)
    );
    assert!(
        c.valid.iter().flatten().all(|v| !v),
        "SIMI flags every point invalid"
    );
    assert!(
        c.descriptions.iter().any(|d| d == "Hüfte li"),
        "Latin-1 descriptions decode"
    );
    let e = to_markers(std::path::Path::new("t.c3d"), &c, false, Some(1.0)).unwrap_err();
    assert_eq!(e.hint, Some(handstand_io::error::Hint::TrustInvalid), "{e}");
    assert!(to_markers(std::path::Path::new("t.c3d"), &c, true, None)
        .unwrap_err()
        .message
        .contains("POINT:UNITS is missing"));
    let m = to_markers(std::path::Path::new("t.c3d"), &c, true, Some(1.0)).unwrap();
    assert!(m.notes.iter().any(|n| n.contains("repeats '100000'")));
    assert!(m.notes.iter().any(|n| n.contains("lost-marker code")));
}

#[test]
fn truncated_and_corrupted_files_are_errors() {
    let Some(path) = shared_data("c3d/sample_01/Eb015pi.c3d") else {
        return;
    };
    let bytes = std::fs::read(path).unwrap();
    // The point data end before the file's last block of padding.
    for cut in [10, 511, 600, 2000, bytes.len() / 2, 3 * bytes.len() / 4] {
        match parse(std::path::Path::new("t.c3d"), &bytes[..cut]) {
            Err(e) => assert!(e.byte_offset.is_some_and(|o| o <= cut), "cut {cut}: {e}"),
            Ok(_) => panic!("a file cut at byte {cut} of {} parsed", bytes.len()),
        }
    }
    let mut wrong = bytes.clone();
    wrong[1] = 0x51;
    assert!(parse(std::path::Path::new("t.c3d"), &wrong)
        .err()
        .is_some_and(|e| e.message.contains("not a C3D file")));
}
